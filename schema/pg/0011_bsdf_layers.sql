-- 0011_bsdf_layers.sql - PostgreSQL dialect of schema/0011_bsdf_layers.sql.
-- What a BSDF XML block says beside its band and
-- direction (docs/formats.md, "BSDF XML"): the Layer element it sits in
-- (0-based; files of several Layer elements keep them all, the first is
-- the one Radiance and the gonio sets use), its WavelengthData's
-- LayerNumber as written ("System", "1", ...; NULL: none) and the
-- Wavelength's type attribute ("Wavelength" for spectral bands; NULL:
-- none), and the WavelengthData's Comments element (NULL: none).  Blocks
-- stored before this migration are of layer 0, without LayerNumber, type
-- or comments (they were exported with LayerNumber "System").
--
-- Versions stored before 0006 have no bsdf_doc, hence no bsdf_summary
-- row: transreg fills both in C right after this migration, in the same
-- transaction, from the raw file kept byte for byte (db/store.c,
-- tr_db__backfill_docs; SQL cannot read XML).

ALTER TABLE bsdf_block ADD COLUMN layer INTEGER NOT NULL DEFAULT 0
    CHECK (layer >= 0);
ALTER TABLE bsdf_block ADD COLUMN layer_number TEXT;
ALTER TABLE bsdf_block ADD COLUMN wavelength_type TEXT;
ALTER TABLE bsdf_block ADD COLUMN comments TEXT;
