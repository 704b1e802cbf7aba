<?xml version="1.0" encoding="UTF-8"?>
<WindowElement xmlns="http://windows.lbl.gov">
<WindowElementType>System</WindowElementType>
<FileType>BSDF</FileType>
<Optical><Layer>
<Material><Name>seed</Name><Thickness unit="Millimeter">2</Thickness><ThermalConductivity>1</ThermalConductivity></Material>
<DataDefinition><IncidentDataStructure>TensorTree4</IncidentDataStructure></DataDefinition>
<WavelengthData><Wavelength unit="Integral">Visible</Wavelength>
<WavelengthDataBlock><WavelengthDataDirection>Transmission Front</WavelengthDataDirection>
<AngleBasis>LBNL/Shirley-Chiu</AngleBasis><ScatteringDataType>BTDF</ScatteringDataType>
<ScatteringData>{ }</ScatteringData>
</WavelengthDataBlock></WavelengthData>
<WavelengthData><Wavelength unit="Integral">Solar</Wavelength>
<WavelengthDataBlock><WavelengthDataDirection>Reflection Back</WavelengthDataDirection>
<AngleBasis>LBNL/Shirley-Chiu</AngleBasis><ScatteringDataType>BTDF</ScatteringDataType>
<ScatteringData>{ 0.2 }</ScatteringData>
</WavelengthDataBlock></WavelengthData>
</Layer></Optical></WindowElement>
