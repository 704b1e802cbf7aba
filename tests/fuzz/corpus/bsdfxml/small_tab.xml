<?xml version="1.0"?>
<WindowElement xmlns="http://windows.lbl.gov">
<WindowElementType>System</WindowElementType>
<Optical><Layer>
<Material><Name>Seed</Name></Material>
<DataDefinition>
<IncidentDataStructure>Columns</IncidentDataStructure>
<AngleBasis>
<AngleBasisName>LBNL/Klems Full</AngleBasisName>
<AngleBasisBlock><Theta>0</Theta><ThetaBounds><LowerTheta>0</LowerTheta><UpperTheta>5</UpperTheta></ThetaBounds><nPhis>1</nPhis></AngleBasisBlock>
<AngleBasisBlock><Theta>10</Theta><ThetaBounds><LowerTheta>5</LowerTheta><UpperTheta>15</UpperTheta></ThetaBounds><nPhis>8</nPhis></AngleBasisBlock>
<AngleBasisBlock><Theta>20</Theta><ThetaBounds><LowerTheta>15</LowerTheta><UpperTheta>25</UpperTheta></ThetaBounds><nPhis>16</nPhis></AngleBasisBlock>
<AngleBasisBlock><Theta>30</Theta><ThetaBounds><LowerTheta>25</LowerTheta><UpperTheta>35</UpperTheta></ThetaBounds><nPhis>20</nPhis></AngleBasisBlock>
<AngleBasisBlock><Theta>40</Theta><ThetaBounds><LowerTheta>35</LowerTheta><UpperTheta>45</UpperTheta></ThetaBounds><nPhis>24</nPhis></AngleBasisBlock>
<AngleBasisBlock><Theta>50</Theta><ThetaBounds><LowerTheta>45</LowerTheta><UpperTheta>55</UpperTheta></ThetaBounds><nPhis>24</nPhis></AngleBasisBlock>
<AngleBasisBlock><Theta>60</Theta><ThetaBounds><LowerTheta>55</LowerTheta><UpperTheta>65</UpperTheta></ThetaBounds><nPhis>24</nPhis></AngleBasisBlock>
<AngleBasisBlock><Theta>70</Theta><ThetaBounds><LowerTheta>65</LowerTheta><UpperTheta>75</UpperTheta></ThetaBounds><nPhis>16</nPhis></AngleBasisBlock>
<AngleBasisBlock><Theta>82.5</Theta><ThetaBounds><LowerTheta>75</LowerTheta><UpperTheta>90</UpperTheta></ThetaBounds><nPhis>12</nPhis></AngleBasisBlock>
</AngleBasis>
</DataDefinition>
<WavelengthData><Wavelength unit="Integral">Visible</Wavelength><WavelengthDataBlock>
<WavelengthDataDirection>Transmission Back</WavelengthDataDirection>
<ColumnAngleBasis>LBNL/Klems Full</ColumnAngleBasis><RowAngleBasis>LBNL/Klems Full</RowAngleBasis>
<ScatteringDataType>BTDF</ScatteringDataType>
<ScatteringData>
2.0	0.01
0.01	2.0
</ScatteringData>
</WavelengthDataBlock></WavelengthData>
</Layer></Optical>
</WindowElement>
