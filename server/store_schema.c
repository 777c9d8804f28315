/*
** store_schema: the store's own migrations (see store_schema.h and
** docs/daemon.md, which documents every table and column); the kinds'
** tables are the kinds' (store_kinds.c).
*/
#include "store_schema.h"

const store_migration store_migrations[] = {
    {1, "jobs table and its indexes",
     "CREATE TABLE jobs (\n"
     "  id INTEGER PRIMARY KEY AUTOINCREMENT,\n"
     "  kind TEXT NOT NULL,\n"
     "  name TEXT,\n"
     "  priority INTEGER NOT NULL DEFAULT 0,\n"
     "  state TEXT NOT NULL CHECK (state IN\n"
     "    ('queued','running','succeeded','failed','cancelled')),\n"
     "  spec TEXT NOT NULL,\n"
     "  params TEXT NOT NULL,\n"
     "  spec_hash TEXT NOT NULL,\n"
     "  progress_fraction REAL NOT NULL DEFAULT 0,\n"
     "  progress_message TEXT NOT NULL DEFAULT '',\n"
     "  eta_s REAL,\n"
     "  cancel_requested INTEGER NOT NULL DEFAULT 0,\n"
     "  attempts INTEGER NOT NULL DEFAULT 0,\n"
     "  created_at INTEGER NOT NULL,\n"
     "  started_at INTEGER,\n"
     "  finished_at INTEGER,\n"
     "  error_code TEXT,\n"
     "  error_message TEXT,\n"
     "  error_field TEXT,\n"
     "  result_dir TEXT,\n"
     "  result_sha256 TEXT,\n"
     "  reused_from INTEGER REFERENCES jobs(id)\n"
     ");\n"
     "CREATE INDEX jobs_queue ON jobs(priority DESC, id) WHERE state = 'queued';\n"
     "CREATE INDEX jobs_state_id ON jobs(state, id);\n"
     "CREATE INDEX jobs_kind_id ON jobs(kind, id);\n"
     "CREATE INDEX jobs_kind_state_id ON jobs(kind, state, id);\n"
     "CREATE INDEX jobs_reusable ON jobs(spec_hash, id) WHERE state = 'succeeded';\n"},
    {3, "job_counts kept by triggers (O(1) health and metrics)",
     "CREATE TABLE job_counts (state TEXT PRIMARY KEY, n INTEGER NOT NULL)\n"
     "  WITHOUT ROWID;\n"
     "INSERT INTO job_counts (state, n) VALUES ('queued', 0), ('running', 0),\n"
     "  ('succeeded', 0), ('failed', 0), ('cancelled', 0);\n"
     "UPDATE job_counts SET n = (SELECT count(*) FROM jobs\n"
     "  WHERE jobs.state = job_counts.state);\n"
     "CREATE TRIGGER jobs_count_insert AFTER INSERT ON jobs BEGIN\n"
     "  UPDATE job_counts SET n = n + 1 WHERE state = NEW.state;\n"
     "END;\n"
     "CREATE TRIGGER jobs_count_delete AFTER DELETE ON jobs BEGIN\n"
     "  UPDATE job_counts SET n = n - 1 WHERE state = OLD.state;\n"
     "END;\n"
     "CREATE TRIGGER jobs_count_update AFTER UPDATE OF state ON jobs\n"
     "  WHEN OLD.state <> NEW.state BEGIN\n"
     "  UPDATE job_counts SET n = n - 1 WHERE state = OLD.state;\n"
     "  UPDATE job_counts SET n = n + 1 WHERE state = NEW.state;\n"
     "END;\n"},
    {4, "detailed progress of a running job (a sweep's angles)",
     "ALTER TABLE jobs ADD COLUMN progress_detail TEXT;\n"},
    {5, "packings: uploaded and sweep-prepared DEM packings",
     "CREATE TABLE packings (\n"
     "  id INTEGER PRIMARY KEY AUTOINCREMENT,\n"
     "  source TEXT NOT NULL CHECK (source IN ('upload','sweep')),\n"
     "  job_id INTEGER REFERENCES jobs(id),\n"
     "  format TEXT NOT NULL,\n"
     "  path TEXT NOT NULL,\n"
     "  grains INTEGER NOT NULL,\n"
     "  mobile_grains INTEGER NOT NULL,\n"
     "  box_lo_x_m REAL, box_lo_y_m REAL, box_lo_z_m REAL,\n"
     "  box_hi_x_m REAL, box_hi_y_m REAL, box_hi_z_m REAL,\n"
     "  d_min_m REAL,\n"
     "  d_max_m REAL,\n"
     "  d_mean_m REAL,\n"
     "  bytes INTEGER NOT NULL,\n"
     "  sha256 TEXT NOT NULL,\n"
     "  created_at INTEGER NOT NULL\n"
     ");\n"
     "CREATE INDEX packings_job ON packings(job_id) WHERE job_id IS NOT NULL;\n"},
    /* 2, 6 and 7 created the summary and per-item tables of the landscape,
    ** flux_fit and dem_sweep kinds; each kind now declares its own tables
    ** and migrations (cr_kind.tables, store_kinds.c), and its migrations
    ** say which of these they were, so that a database those created is
    ** not migrated twice.  What the kinds find is recorded here. */
    {8, "kind_schema: the migrations of each kind's own tables",
     "CREATE TABLE kind_schema (\n"
     "  kind TEXT PRIMARY KEY,\n"
     "  version INTEGER NOT NULL\n"
     ") WITHOUT ROWID;\n"
     "CREATE TABLE kind_schema_legacy (store_version INTEGER NOT NULL);\n"
     "INSERT INTO kind_schema_legacy (store_version)\n"
     "  SELECT user_version FROM pragma_user_version;\n"},
    /* Rows from before users existed keep owner_id NULL here; the daemon
    ** gives them to the first admin at start (users_adopt_orphans), since
    ** a migration runs before any user can exist. */
    {9, "users and tokens; the owner of every job and packing",
     "CREATE TABLE users (\n"
     "  id INTEGER PRIMARY KEY AUTOINCREMENT,\n"
     "  name TEXT NOT NULL UNIQUE,\n"
     "  is_admin INTEGER NOT NULL DEFAULT 0,\n"
     "  token_sha256 TEXT UNIQUE,\n"
     "  created_at INTEGER NOT NULL,\n"
     "  revoked_at INTEGER\n"
     ");\n"
     "ALTER TABLE jobs ADD COLUMN owner_id INTEGER REFERENCES users(id);\n"
     "ALTER TABLE jobs ADD COLUMN shared INTEGER NOT NULL DEFAULT 0;\n"
     "ALTER TABLE packings ADD COLUMN owner_id INTEGER REFERENCES users(id);\n"
     "CREATE INDEX jobs_owner_id ON jobs(owner_id, id);\n"
     "CREATE INDEX jobs_owner_state_id ON jobs(owner_id, state, id);\n"},
    {10, "audit: every state-changing request; the request that made a job",
     "CREATE TABLE audit (\n"
     "  id INTEGER PRIMARY KEY AUTOINCREMENT,\n"
     "  at INTEGER NOT NULL,\n"
     "  user_id INTEGER,\n"
     "  user_name TEXT,\n"
     "  client TEXT NOT NULL,\n"
     "  request_id TEXT NOT NULL,\n"
     "  method TEXT NOT NULL,\n"
     "  path TEXT NOT NULL,\n"
     "  status INTEGER NOT NULL,\n"
     "  outcome TEXT NOT NULL,\n"
     "  job_id INTEGER\n"
     ");\n"
     "CREATE INDEX audit_user_at ON audit(user_id, at);\n"
     "ALTER TABLE jobs ADD COLUMN request_id TEXT;\n"},
    {11, "fair share: worker slots a running job holds; each owner's queue",
     "ALTER TABLE jobs ADD COLUMN slots INTEGER NOT NULL DEFAULT 0;\n"
     "CREATE INDEX jobs_owner_queue ON jobs(owner_id, priority DESC, id)\n"
     "  WHERE state = 'queued';\n"},
    /* result_bytes is what a job's own result directory holds (NULL for a
    ** reused job, which shares another's); a user's stored bytes are the
    ** sum of these and of their uploaded packings. */
    {12, "quotas: per-user overrides of the configured limits; result sizes",
     "CREATE TABLE user_limits (\n"
     "  user_id INTEGER NOT NULL REFERENCES users(id),\n"
     "  name TEXT NOT NULL CHECK (name IN\n"
     "    ('queued_jobs','stored_bytes','submissions_per_minute')),\n"
     "  value INTEGER NOT NULL CHECK (value >= 0),\n"
     "  PRIMARY KEY (user_id, name)\n"
     ") WITHOUT ROWID;\n"
     "ALTER TABLE jobs ADD COLUMN result_bytes INTEGER;\n"},
    /* purge_pending: 1 delete, 2 keep a tombstone; set by the first of a
    ** purge's two transactions, so that the start after a crash finishes
    ** it (server/purge.c). */
    {13, "retention: purges in progress, tombstones, reuses of a result",
     "ALTER TABLE jobs ADD COLUMN purge_pending INTEGER NOT NULL DEFAULT 0;\n"
     "ALTER TABLE jobs ADD COLUMN purged_at INTEGER;\n"
     "ALTER TABLE packings ADD COLUMN purge_pending INTEGER NOT NULL DEFAULT 0;\n"
     "CREATE INDEX jobs_purge_pending ON jobs(id) WHERE purge_pending <> 0;\n"
     "CREATE INDEX packings_purge_pending ON packings(id) WHERE purge_pending <> 0;\n"
     "CREATE INDEX jobs_reused_from ON jobs(reused_from) WHERE reused_from IS NOT NULL;\n"
     "CREATE INDEX jobs_retention ON jobs(finished_at) WHERE purged_at IS NULL\n"
     "  AND state IN ('succeeded','failed','cancelled');\n"},
    /* Queued and running jobs per owner (owner 0: none), kept by triggers
    ** as job_counts is, so that /metrics, the list's counts and the
    ** queued_jobs quota read one row per user instead of counting. */
    {14, "user_job_counts: each owner's queued and running jobs",
     "CREATE TABLE user_job_counts (\n"
     "  owner_id INTEGER NOT NULL,\n"
     "  state TEXT NOT NULL,\n"
     "  n INTEGER NOT NULL,\n"
     "  PRIMARY KEY (owner_id, state)\n"
     ") WITHOUT ROWID;\n"
     "INSERT INTO user_job_counts (owner_id, state, n)\n"
     "  SELECT coalesce(owner_id, 0), state, count(*) FROM jobs\n"
     "  WHERE state IN ('queued','running') GROUP BY 1, 2;\n"
     "CREATE TRIGGER user_counts_insert AFTER INSERT ON jobs\n"
     "  WHEN NEW.state IN ('queued','running') BEGIN\n"
     "  INSERT INTO user_job_counts (owner_id, state, n)\n"
     "    VALUES (coalesce(NEW.owner_id, 0), NEW.state, 1)\n"
     "    ON CONFLICT (owner_id, state) DO UPDATE SET n = n + 1;\n"
     "END;\n"
     "CREATE TRIGGER user_counts_delete AFTER DELETE ON jobs\n"
     "  WHEN OLD.state IN ('queued','running') BEGIN\n"
     "  UPDATE user_job_counts SET n = n - 1\n"
     "    WHERE owner_id = coalesce(OLD.owner_id, 0) AND state = OLD.state;\n"
     "END;\n"
     "CREATE TRIGGER user_counts_update AFTER UPDATE OF state, owner_id ON jobs\n"
     "  WHEN OLD.state <> NEW.state OR OLD.owner_id IS NOT NEW.owner_id BEGIN\n"
     "  UPDATE user_job_counts SET n = n - 1\n"
     "    WHERE OLD.state IN ('queued','running')\n"
     "    AND owner_id = coalesce(OLD.owner_id, 0) AND state = OLD.state;\n"
     "  INSERT INTO user_job_counts (owner_id, state, n)\n"
     "    SELECT coalesce(NEW.owner_id, 0), NEW.state, 1\n"
     "    WHERE NEW.state IN ('queued','running')\n"
     "    ON CONFLICT (owner_id, state) DO UPDATE SET n = n + 1;\n"
     "END;\n"},
    /* "after": a queued job with blocked > 0 waits for that many of the
    ** jobs it names in job_deps (docs/daemon.md, "Dependencies").  The
    ** owner's queue index leaves it out, so the fair-share pick stays one
    ** index lookup per owner.  The triggers are the only code that moves a
    ** dependent: every way a job ends (finish, cancel, recovery after a
    ** crash) is an UPDATE of state, and the connection turns on
    ** recursive_triggers so that a failure reaches the dependents of
    ** dependents. */
    {15, "after: job dependencies, blocked jobs out of the queue index",
     "ALTER TABLE jobs ADD COLUMN blocked INTEGER NOT NULL DEFAULT 0;\n"
     "CREATE TABLE job_deps (\n"
     "  job_id INTEGER NOT NULL REFERENCES jobs(id) ON DELETE CASCADE,\n"
     "  after_id INTEGER NOT NULL,\n"
     "  PRIMARY KEY (job_id, after_id)\n"
     ") WITHOUT ROWID;\n"
     "CREATE INDEX job_deps_after ON job_deps(after_id);\n"
     "DROP INDEX jobs_owner_queue;\n"
     "CREATE INDEX jobs_owner_queue ON jobs(owner_id, priority DESC, id)\n"
     "  WHERE state = 'queued' AND blocked = 0;\n"
     "CREATE TRIGGER job_deps_succeeded AFTER UPDATE OF state ON jobs\n"
     "  WHEN NEW.state = 'succeeded' AND OLD.state <> 'succeeded' BEGIN\n"
     "  UPDATE jobs SET blocked = blocked - 1,\n"
     "    progress_message = CASE WHEN blocked = 1 THEN 'queued' ELSE progress_message END\n"
     "    WHERE state = 'queued' AND blocked > 0\n"
     "    AND id IN (SELECT job_id FROM job_deps WHERE after_id = NEW.id);\n"
     "END;\n"
     "CREATE TRIGGER job_deps_failed AFTER UPDATE OF state ON jobs\n"
     "  WHEN NEW.state IN ('failed','cancelled') AND OLD.state NOT IN ('failed','cancelled')\n"
     "  BEGIN\n"
     "  UPDATE jobs SET state = 'failed', finished_at = NEW.finished_at,\n"
     "    progress_message = 'failed', eta_s = NULL, blocked = 0,\n"
     "    error_code = 'dependency_failed', error_field = 'after',\n"
     "    error_message = 'after: job ' || NEW.id || ', which this job runs after, ' ||\n"
     "      CASE NEW.state WHEN 'failed' THEN 'failed' ELSE 'was cancelled' END ||\n"
     "      '; this job did not start'\n"
     "    WHERE state = 'queued'\n"
     "    AND id IN (SELECT job_id FROM job_deps WHERE after_id = NEW.id);\n"
     "END;\n"},
    /* NULL for the packings stored before: packings_init reads their
    ** files' side_walls attribute once and fills it in. */
    {16, "packings.side_walls: what a packing was built for in y",
     "ALTER TABLE packings ADD COLUMN side_walls TEXT\n"
     "  CHECK (side_walls IN ('none','flat','rough'));\n"},
};

const int store_migrations_count =
    (int)(sizeof store_migrations / sizeof store_migrations[0]);
