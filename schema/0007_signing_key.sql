-- 0007_signing_key.sql - the registry's public signing keys and when
-- each was the one it signed with (docs/trust.md).  The secret keys are
-- never here: each lives in a file of mode 0600 ('transreg key init').
--
-- key_id is minisign's key id as minisign prints it (16 upper-case hex
-- digits), public_key minisign's base64 public key line.  At most one
-- key is current (valid_until NULL); rotating retires it (valid_until
-- from NULL to a time, the only change allowed) and adds the next one
-- in the same transaction.  Rows are never deleted: a retired key still
-- verifies what it signed.

CREATE TABLE signing_key (
	id		INTEGER PRIMARY KEY,
	key_id		TEXT NOT NULL UNIQUE CHECK (length(key_id) = 16),
	public_key	TEXT NOT NULL UNIQUE CHECK (length(public_key) = 56),
	valid_from	TEXT NOT NULL,
	valid_until	TEXT CHECK (valid_until >= valid_from),
	created_by	TEXT NOT NULL
);

CREATE UNIQUE INDEX signing_key_one_current ON signing_key((valid_until IS NULL))
WHERE valid_until IS NULL;

CREATE TRIGGER signing_key_retire_only BEFORE UPDATE ON signing_key
WHEN NEW.id IS NOT OLD.id OR NEW.key_id IS NOT OLD.key_id
    OR NEW.public_key IS NOT OLD.public_key
    OR NEW.valid_from IS NOT OLD.valid_from
    OR NEW.created_by IS NOT OLD.created_by
    OR OLD.valid_until IS NOT NULL OR NEW.valid_until IS NULL
BEGIN SELECT RAISE(ABORT, 'signing keys can only be retired'); END;
CREATE TRIGGER signing_key_nodelete BEFORE DELETE ON signing_key
BEGIN SELECT RAISE(ABORT, 'signing keys can only be retired'); END;
