#pragma once
#include "db.h"

namespace furrow::server {
// The schema version this build writes (PRAGMA user_version). Migrations run in order from the
// file's version up to this one, each in its own transaction; a file from a newer build is refused.
inline constexpr int kSchemaVersion = 5;
// Migrates up to `to_version` (a test makes a file of an earlier version with it; the server
// always goes to kSchemaVersion).
void migrate(Db& db, int to_version = kSchemaVersion);
}  // namespace furrow::server
