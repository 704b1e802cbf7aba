/* list.h - every unit test, as T(name), one list file per module so that
 * modules can be worked on apart. */
#include "tests/unit/list_common.h"
#include "tests/unit/list_ingest.h"
#include "tests/unit/list_manifest.h"
#include "tests/unit/list_db.h"
#include "tests/unit/list_qa.h"
#include "tests/unit/list_report.h"
#include "tests/unit/list_bsdfxml.h"
#include "tests/unit/list_rad.h"
#include "tests/unit/list_bsdfxml_export.h"
#include "tests/unit/list_hid.h"
#include "tests/unit/list_scene.h"
#include "tests/unit/list_access.h"
