openapi: 3.1.0
# The single description of creepd's HTTP API.  The daemon (server/), the
# client (client/creepctl), the curl examples (deploy/examples/) and the
# contract tests are all written against this file; change it first.
info:
  title: creepd
  version: 0.1.0
  summary: Job daemon for granular-creep (DEM) and hillslope-evolution simulations.
  description: |
    Researchers submit simulation jobs as JSON, poll their progress and fetch
    results as JSON summaries and HDF5 files.

    Conventions:
    * Every request and response body is JSON (`application/json`) except
      `GET /v1/jobs/{id}/result.h5` and `GET /v1/packings/{id}.h5` (HDF5),
      `POST /v1/packings` (a LAMMPS data file or an HDF5 packing),
      `GET /metrics` (Prometheus text), `GET /v1/jobs/{id}/result.csv`
      (CSV), `GET /v1/jobs/{id}/final.data` and `final.dump` (LAMMPS
      text) and `GET /v1/openapi.yaml` (this document).
    * The HDF5 files and LAMMPS exports answer HEAD, and one byte range (`Range`, 206; 416
      when it cannot be served) for resumable downloads.
    * Every error answer has the body `{"error": {"code", "message", "field"?}}`.
      `field` names the offending field as a JSON path (`params.flux_law.beta`)
      or, for the query string, the parameter name (`limit`).
    * Timestamps are RFC 3339 UTC strings with millisecond precision
      (`2024-05-01T12:34:56.789Z`) or null.
    * Job ids are positive integers.  A path id that is not a decimal positive
      integer of at most 18 digits is answered 404.
    * Numbers in JSON bodies must be finite; `NaN`, `Infinity` and numbers that
      overflow a double (`1e999`) are not JSON that creepd accepts (400).
    * Request bodies are limited (default 4 MiB, configurable): 413 beyond it.
      Packing uploads have their own limit (`max_upload_bytes`, default
      64 MiB) and are streamed to disk, never held in memory.
    * The HTTP layer is strict and bounded (docs/daemon.md, "Limits of the
      HTTP layer"): one request per connection (`Connection: close`); a
      malformed or ambiguous head is answered 400 `malformed_request`; a
      head that does not arrive within `headers_timeout_s` 408
      `request_timeout`, one over `max_header_bytes` 431
      `headers_too_large`, an HTTP version other than 1.0 and 1.1 505
      `http_version_not_supported`, and a connection shed at the
      connection limits 503 `unavailable`: these come before any operation
      is known, on any path, with the same error body.  State-changing
      requests with a foreign `Origin` get 403 `forbidden_origin`.
    * Every request but `GET /v1/health` carries a user's token:
      `Authorization: Bearer TOKEN` (`creepd user add NAME` makes a user and
      prints its token; the first start writes the admin's to
      DATA_DIR/admin.token).  A missing, malformed, unknown or revoked token
      is 401 with `WWW-Authenticate: Bearer`, one body for all; a token in
      the query string is 401 too.  Users see and change their own jobs and
      packings (another user's id is 404, as if absent); admins see all.
    * Every answer carries `X-Request-Id`: the request's own when it sent a
      valid one (1 to 64 of `[A-Za-z0-9._:-]`), else one creepd made.  It
      is in the daemon's log lines of the request and of the job it made;
      every state-changing request is also kept in the audit table.
  license:
    name: see repository
security:
  - bearer: []
servers:
  - url: http://127.0.0.1:8080
    description: default listen address of `creepd serve`

tags:
  - name: jobs
    description: Submit, watch, cancel and fetch simulation jobs.
  - name: packings
    description: DEM packings that dem_sweep jobs start from by id (uploaded, or prepared by a sweep).
  - name: system
    description: Health, version and metrics of the daemon.
  - name: users
    description: Users and their tokens (admins only).
  - name: web
    description: The web page (docs/web.md) and its stream of job changes.

paths:
  /v1/jobs:
    post:
      tags: [jobs]
      operationId: submitJob
      summary: Submit a job
      description: |
        Validates the submission, stores it and answers 201 with the job (state
        `queued`).  The job row is committed to the store before the answer is
        sent, so an accepted job survives any crash of the daemon.

        With `"reuse": true`, if a succeeded job with the same `spec_hash`
        (kind plus canonical params) exists, the new job is created already
        `succeeded`, with `reused_from` set to that job's id; it shares that
        job's result files (results are immutable, so they are shared, not
        copied).  Otherwise the job is queued as usual.

        A JSON array of 1 to 100 submissions is validated whole before
        anything is stored, then stored in one transaction: all or none.
        The answer is then `{"jobs": [...]}` in the array's order (Location
        names the first); a refusal names the element, as field
        `[2].params.n`.  `after` makes a job wait for others (docs/daemon.md,
        "Dependencies").

        A job whose estimated cost exceeds the server's limits is refused
        422 naming the limit and the estimate: for dem_sweep
        `sweep_max_grain_steps` and the other sweep limits, for landscape
        `landscape_max_cell_steps` (cells x solver.max_steps, default 1e13)
        and `landscape_max_result_json_bytes` / `landscape_max_result_h5_bytes`
        (the result's estimated size, defaults 64 MiB and 1 GiB; docs/daemon.md,
        "Limits on hostile input").
      requestBody:
        required: true
        content:
          application/json:
            schema:
              oneOf:
                - {$ref: '#/components/schemas/Submission'}
                - type: array
                  minItems: 1
                  maxItems: 100
                  items: {$ref: '#/components/schemas/Submission'}
            examples:
              chain:
                summary: Two jobs, the second after the first (an array, all or none)
                value:
                  - {kind: landscape, name: spin-up, preset: ocr-fig5}
                  - {kind: flux_fit, name: fit-after, after: [{array_index: 0}], preset: table-s1-yoo2007}
              landscape:
                summary: The ocr-fig5 landscape preset
                value: {kind: landscape, name: ocr-fig5, preset: ocr-fig5, params: {}}
              flux_fit:
                value: {kind: flux_fit, params: {S: [0.1, 0.3, 0.6], q: [0.0002, 0.0009, 0.004]}}
              dem_sweep_preset:
                summary: The paper-fig2-small DEM sweep preset, at two of its angles
                value: {kind: dem_sweep, name: fig2-small, preset: paper-fig2-small, params: {theta_deg: [24, 26]}}
              dem_sweep:
                summary: A DEM inclination sweep (params in schemas/dem_sweep.schema.json)
                value:
                  kind: dem_sweep
                  params:
                    grains: {count: 4000, diameter_m: [0.0026, 0.0042], density_kg_m3: 2500}
                    box: {L_x_d: 30, L_y_d: 6}
                    contact: {model: hertz_mindlin, E_Pa: 5.0e+7, poisson: 0.45, friction: 0.5, restitution: 0.01}
                    timestep_s: auto
                    prepare: {settle_s: 1.0}
                    theta_deg: [20, 24, 26, 28]
                    run_s: 5.0
                    average_last_s: 2.0
                    bins: 40
                    perturbation_m: [0, 1.0e-5]
                    seed: 1
                    engine: native
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '201':
          description: Accepted (or answered from a reusable job).
          headers:
            Location:
              description: /v1/jobs/{id}
              schema: {type: string, examples: [/v1/jobs/42]}
          content:
            application/json:
              schema:
                oneOf:
                  - {$ref: '#/components/schemas/Job'}
                  - {$ref: '#/components/schemas/JobBatch'}
        '400': {$ref: '#/components/responses/MalformedJson'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/ValidationFailed'}
        '429': {$ref: '#/components/responses/TooManyRequests'}
        '503': {$ref: '#/components/responses/Unavailable'}
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '500': {$ref: '#/components/responses/Internal'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}
    get:
      tags: [jobs]
      operationId: listJobs
      summary: List jobs, newest first
      description: |
        Pages of jobs, newest first.  To keep pages light the items carry no
        `spec` and no `params` (fetch the job for those).  Pass `next_cursor`
        back as `cursor` for the next page; `next_cursor` is null on the last
        page.  Cursors are opaque strings.  Unknown query parameters and bad
        values are answered 422 with `field` naming the parameter.
      parameters:
        - name: state
          in: query
          schema: {$ref: '#/components/schemas/JobState'}
        - name: kind
          in: query
          schema: {type: string, minLength: 1, maxLength: 64}
        - name: limit
          in: query
          schema: {type: integer, minimum: 1, maximum: 500, default: 50}
        - name: cursor
          in: query
          schema: {type: string}
        - name: owner
          in: query
          description: Admins only (403 otherwise); the jobs of this user.  Without it a user lists their own jobs, an admin everyone's.
          schema: {type: string, pattern: '^[a-z_][a-z0-9_-]{0,31}$'}
        - name: name
          in: query
          description: Jobs whose name starts with this (case-sensitive; jobs without a name never match).
          schema: {type: string, minLength: 1, maxLength: 800}
        - name: created_after
          in: query
          description: Jobs created at or after this UTC time (YYYY-MM-DDTHH:MM:SS, optional .fff, then Z).
          schema: {type: string, format: date-time, examples: ['2026-12-22T04:00:00Z']}
        - name: created_before
          in: query
          description: Jobs created before this UTC time (same form).
          schema: {type: string, format: date-time, examples: ['2026-12-23T00:00:00Z']}
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '200':
          description: One page.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/JobList'}
        '422': {$ref: '#/components/responses/ValidationFailed'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}

  /v1/jobs/{id}:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJob
      summary: One job
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: The job.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Job'}
        '404': {$ref: '#/components/responses/NotFound'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}
    delete:
      tags: [jobs]
      operationId: cancelJob
      summary: Cancel a job, or purge a finished one
      description: |
        A queued job becomes `cancelled` at once.  A running job stays
        `running` with progress message `cancelling` until its worker stops it
        at the next safe point (within about a second), then becomes
        `cancelled` (if the computation completes before it notices, the job
        ends `succeeded`).  A running dem_sweep stops all its angles and keeps
        those that finished as a partial result (`/result` with
        `"partial": true`).  A finished job (succeeded, failed, cancelled) is
        answered 409.  Cancelling a job that is already `cancelling` answers
        200 again.  A job whose run ended while the store could not take its
        outcome (a full, read-only or deleted data directory) is recorded
        first (then 409); while the store still refuses writes the cancel is
        503 (507 when the disk is under `min_free_bytes`), never left
        hanging.

        With `purge=true` (the owner or an admin) a finished job's files and
        rows are removed at once (a crash in between leaves it whole or
        gone); it then answers 404.  409 for a job that has not finished, or
        whose result a later job reuses (purge that one first).
      parameters:
        - name: purge
          in: query
          required: false
          description: true purges a finished job instead of cancelling.
          schema: {type: boolean, default: false}
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '200':
          description: The job after the cancel, or (purge=true) what was purged.
          content:
            application/json:
              schema:
                oneOf:
                  - {$ref: '#/components/schemas/Job'}
                  - {$ref: '#/components/schemas/JobPurged'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/ValidationFailed'}
        '503': {$ref: '#/components/responses/Unavailable'}
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}

  /v1/jobs/{id}/result:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobResult
      summary: The job's result as JSON (summary and arrays)
      description: |
        The kind's result object (see the kind's schema in schemas/) with
        `job_id` added; for a dem_sweep whose packing it prepared, also
        `packing_id`, the id under which that packing is kept
        (GET /v1/packings/{id}).  409 unless the job is `succeeded`, or a
        `cancelled` dem_sweep that kept the angles it finished (its result
        says `"partial": true`).
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: The result.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Result'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '410': {$ref: '#/components/responses/Gone'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}

  /v1/jobs/{id}/result.h5:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobResultHdf5
      summary: The job's full result as an HDF5 file
      description: |
        Streamed from the stored file, with Content-Length.  409 unless the
        job is `succeeded` (or a cancelled dem_sweep with a partial result,
        as for `/result`).  The stored SHA-256 of the file is sent in the
        `X-Content-SHA256` header.  One byte range may be asked for
        (`Range: bytes=FIRST-LAST`, `FIRST-` or `-SUFFIX`): 206 with those
        bytes, for resuming a download; the hash is still the whole file's.
        The layout of the file: docs/results-hdf5.md.
      parameters:
        - $ref: '#/components/parameters/Range'
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: The HDF5 file.
          headers:
            Content-Length:
              schema: {type: integer}
            Accept-Ranges: {$ref: '#/components/headers/AcceptRanges'}
            X-Content-SHA256: {$ref: '#/components/headers/ContentSha256'}
            Content-Disposition:
              schema: {type: string, examples: ['attachment; filename="job-42.h5"']}
          content:
            application/x-hdf5:
              schema: {type: string, contentMediaType: application/x-hdf5}
        '206': {$ref: '#/components/responses/PartialHdf5'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '410': {$ref: '#/components/responses/Gone'}
        '416': {$ref: '#/components/responses/RangeNotSatisfiable'}
        '500': {$ref: '#/components/responses/Internal'}
    head:
      tags: [jobs]
      operationId: headJobResultHdf5
      summary: The headers of the HDF5 result, without the file
      description: The answer GET would give (Content-Length, X-Content-SHA256, Accept-Ranges), with no body.
      parameters:
        - $ref: '#/components/parameters/Range'
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: The file's headers.
          headers:
            Content-Length:
              schema: {type: integer}
            Accept-Ranges: {$ref: '#/components/headers/AcceptRanges'}
            X-Content-SHA256: {$ref: '#/components/headers/ContentSha256'}
        '206':
          description: The headers of the range's answer.
          headers:
            Content-Range: {$ref: '#/components/headers/ContentRange'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '410': {$ref: '#/components/responses/Gone'}
        '416': {$ref: '#/components/responses/RangeNotSatisfiable'}
        '500': {$ref: '#/components/responses/Internal'}

  /v1/jobs/{id}/result.csv:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs]
      operationId: getJobResultCsv
      summary: The job's rows of one SQL table as CSV
      description: |
        The rows the job's kind stored for it (docs/daemon.md, "Tables"), as
        RFC 4180 CSV with a header of the table's columns; NULL is an empty
        field.  `table` is `summaries` (every kind's summary row),
        `angles` (dem_sweep_angles) or `profiles` (dem_sweep_bins, one row per
        angle and depth bin).  A reused job's rows are the reused job's.
      parameters:
        - name: table
          in: query
          required: true
          description: summaries, angles or profiles.
          schema: {type: string, examples: [angles]}
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: The rows.
          headers:
            Content-Disposition:
              schema: {type: string, examples: ['attachment; filename="job-42-angles.csv"']}
          content:
            text/csv:
              schema: {type: string}
              example: "job_id,theta_deg,perturbation_m,state\r\n42,26,0,done\r\n"
        '404':
          description: No such job (or another user's), or no table of that name (code `not_found`, field `table`).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Error'}
              example: {error: {code: not_found, message: 'no table "bins": the tables are summaries, angles, profiles', field: table}}
        '409':
          description: The job has no result yet, or its kind has no such table (code `conflict`, field `table`).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Error'}
              example: {error: {code: conflict, message: "a landscape job has no angles table: only dem_sweep jobs have angles and profiles", field: table}}
        '410': {$ref: '#/components/responses/Gone'}
        '422': {$ref: '#/components/responses/ValidationFailed'}
        '500': {$ref: '#/components/responses/Internal'}
    head:
      tags: [jobs]
      operationId: headJobResultCsv
      summary: The headers of the CSV export, without the rows
      parameters:
        - name: table
          in: query
          required: true
          description: summaries, angles or profiles.
          schema: {type: string}
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: The export's headers.
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '410': {$ref: '#/components/responses/Gone'}
        '422': {$ref: '#/components/responses/ValidationFailed'}
        '500': {$ref: '#/components/responses/Internal'}

  /v1/jobs/{id}/final.data:
    parameters:
      - $ref: '#/components/parameters/JobId'
      - $ref: '#/components/parameters/ThetaDeg'
      - $ref: '#/components/parameters/PerturbationM'
    get:
      tags: [jobs]
      operationId: getJobFinalData
      summary: A dem_sweep angle's final grains as a LAMMPS data file
      description: |
        The grains of one angle at the end of its run (the result file's
        `<angle>/final_state`), as a LAMMPS data file (atom_style sphere,
        with Velocities) that `read_data` and OVITO read.  The same bytes
        each time, so HEAD, one Range and X-Content-SHA256 work as for
        result.h5.  Angles of both engines keep a final state (the lammps
        engine's is its last segment's write_data); an angle of a job from
        before final states has none (409, saying so).
      parameters:
        - $ref: '#/components/parameters/Range'
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200': {$ref: '#/components/responses/LammpsText'}
        '206': {$ref: '#/components/responses/PartialLammpsText'}
        '404': {$ref: '#/components/responses/NoSuchAngle'}
        '409': {$ref: '#/components/responses/NoFinalState'}
        '410': {$ref: '#/components/responses/Gone'}
        '416': {$ref: '#/components/responses/RangeNotSatisfiable'}
        '422': {$ref: '#/components/responses/ValidationFailed'}
        '500': {$ref: '#/components/responses/Internal'}
    head:
      tags: [jobs]
      operationId: headJobFinalData
      summary: The headers of the LAMMPS data file, without it
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200': {description: The file's headers.}
        '404': {$ref: '#/components/responses/NoSuchAngle'}
        '409': {$ref: '#/components/responses/NoFinalState'}
        '410': {$ref: '#/components/responses/Gone'}
        '422': {$ref: '#/components/responses/ValidationFailed'}
        '500': {$ref: '#/components/responses/Internal'}

  /v1/jobs/{id}/final.dump:
    parameters:
      - $ref: '#/components/parameters/JobId'
      - $ref: '#/components/parameters/ThetaDeg'
      - $ref: '#/components/parameters/PerturbationM'
    get:
      tags: [jobs]
      operationId: getJobFinalDump
      summary: A dem_sweep angle's final grains as a LAMMPS dump (OVITO)
      description: |
        The same grains as final.data as one frame of a LAMMPS text dump
        (`ITEM: ATOMS id type x y z ix iy iz vx vy vz diameter`, the
        timestep the angle's step count), which OVITO opens and LAMMPS's
        `read_dump` reads.  HEAD, Range and X-Content-SHA256 as for
        final.data.
      parameters:
        - $ref: '#/components/parameters/Range'
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200': {$ref: '#/components/responses/LammpsText'}
        '206': {$ref: '#/components/responses/PartialLammpsText'}
        '404': {$ref: '#/components/responses/NoSuchAngle'}
        '409': {$ref: '#/components/responses/NoFinalState'}
        '410': {$ref: '#/components/responses/Gone'}
        '416': {$ref: '#/components/responses/RangeNotSatisfiable'}
        '422': {$ref: '#/components/responses/ValidationFailed'}
        '500': {$ref: '#/components/responses/Internal'}
    head:
      tags: [jobs]
      operationId: headJobFinalDump
      summary: The headers of the LAMMPS dump, without it
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200': {description: The file's headers.}
        '404': {$ref: '#/components/responses/NoSuchAngle'}
        '409': {$ref: '#/components/responses/NoFinalState'}
        '410': {$ref: '#/components/responses/Gone'}
        '422': {$ref: '#/components/responses/ValidationFailed'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}

  /v1/jobs/{id}/summary:
    parameters:
      - $ref: '#/components/parameters/JobId'
    get:
      tags: [jobs, web]
      operationId: getJobSummary
      summary: The job's result as `creepctl result` prints it
      description: |
        The kind's readable summary of the result (landscape: relief,
        gradient, x_c, steady state; flux_fit: each law's parameters;
        dem_sweep: the angle table, the collapse and the repose angle), as
        plain text, streamed from the file written when the job ended.
        The same answers as `/result` when there is none (409, 410).
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: The summary.
          content:
            text/plain:
              schema: {type: string}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '410': {$ref: '#/components/responses/Gone'}
        '500': {$ref: '#/components/responses/Internal'}

  /v1/events:
    get:
      tags: [web]
      operationId: getEvents
      summary: Server-sent events of the caller's jobs (text/event-stream)
      description: |
        A stream that stays open: an `event: job` for every change of a
        job the caller may read (submission, start, progress, end,
        cancel), whose `data` is the job as `GET /v1/jobs` lists it; an
        `event: reset` (data `{"reason": ...}`) when the events after the
        `Last-Event-ID` sent are no longer held (the ring keeps the last
        1024 events; ids of an earlier daemon run are unknown), after which
        the client re-reads the list; and a `: keep-alive` comment after
        `event_keepalive_s` (15) seconds without output.  The stream ends
        after `event_stream_lifetime_s` (3600; 0: never), between two
        events and after a comment saying so; the client reconnects with
        `Last-Event-ID` and misses nothing.  Event ids are
        `BOOT-SEQ`.  At most `max_event_streams_per_user` (8) streams per
        user and `max_event_streams` (64) in all: beyond, 429.  Read it
        with `fetch()` (an EventSource cannot send the Authorization
        header, and tokens are never accepted in a URL); docs/web.md.
      parameters:
        - name: Last-Event-ID
          in: header
          required: false
          description: The id of the last event received; the stream resumes after it.
          schema: {type: string, examples: ['1797915539012-42']}
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: The stream (chunked; it ends after `event_stream_lifetime_s`, or when the daemon stops).
          content:
            text/event-stream:
              schema: {type: string}
              example: "id: 1797915539012-7\nevent: job\ndata: {\"id\":1,\"kind\":\"landscape\",\"state\":\"running\"}\n\n"
        '413': {$ref: '#/components/responses/TooLarge'}
        '429':
          description: |
            Too many streams open (code `too_many_requests`): `limit` is
            `max_event_streams_per_user` or `max_event_streams`.
          headers:
            Retry-After:
              description: Seconds to wait before connecting again.
              schema: {type: integer, minimum: 1, examples: [10]}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Error'}
              example: {error: {code: too_many_requests, message: "you have 8 event streams open, the limit of max_event_streams_per_user = 8; close one (a tab) first", limit: max_event_streams_per_user, limit_value: 8}}
        '503': {$ref: '#/components/responses/Unavailable'}

  /:
    get:
      tags: [web]
      operationId: getWebPage
      summary: The web page
      security: []
      description: |
        The page's HTML (docs/web.md); it asks for a token, which it keeps
        in the tab's session storage and sends only as the Authorization
        header of its API calls.  Public, like its scripts: they hold no
        data.
      responses:
        '200':
          description: The page.
          content:
            text/html:
              schema: {type: string}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '413': {$ref: '#/components/responses/TooLarge'}

  /web/{file}:
    parameters:
      - name: file
        in: path
        required: true
        description: One of the page's files; any other name is 404 (no request names a server path).
        schema:
          type: string
          enum: [style.css, api.js, events.js, jobs.js, job.js, plots.js, ui.js, app.js, chart.js]
    get:
      tags: [web]
      operationId: getWebFile
      summary: A script or style sheet of the web page
      security: []
      description: |
        `chart.js` is Debian's libjs-chart.js
        (/usr/share/javascript/chart.js/chart.min.js); the others are
        installed with creepd (share/creepd/web).  404 naming the missing
        package when one is not installed.
      responses:
        '200':
          description: The file.
          content:
            text/javascript:
              schema: {type: string}
            text/css:
              schema: {type: string}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '404': {$ref: '#/components/responses/NotFound'}
        '413': {$ref: '#/components/responses/TooLarge'}

  /v1/packings:
    post:
      tags: [packings]
      operationId: uploadPacking
      summary: Upload a DEM packing
      description: |
        The body is the packing itself: a LAMMPS data file (atom_style sphere,
        `Atoms # sphere` and optionally `Velocities`; type 2 grains are the
        frozen base) as `application/x-lammps-data` or `text/plain`, or an
        HDF5 packing as written by creepd (`/packing` group: id, type, radius,
        mass, position, image, velocity, omega, box attributes) as
        `application/x-hdf5`.  The body is streamed to disk (at most
        `max_upload_bytes`, default 64 MiB; 413 beyond), read with the DEM
        engine's own readers and checked (grains with positive sizes and
        masses, finite positions and velocities, a non-empty box, at least
        one mobile grain, no more grains than `sweep_max_grains`); it is then
        stored as an HDF5 packing and answered 201 with its id.  A body that
        is not a usable packing is answered 422 with `field` `body`; nothing
        is stored.  Name the packing in a dem_sweep with
        `params.packing.id`.
        The physical rules (docs/daemon.md, "Limits on hostile input"): unique
        ids >= 1, types 1 or 2, radii within an HDF5 summary's declared range,
        positions within the box, speeds at most 1000 m/s, every HDF5
        dataset exactly n_grains long and written (not left at its fill
        value), and no more grains declared than the body's bytes can hold
        (14 a grain for a data file, 16 for HDF5), checked before anything
        is allocated; the 422 names the grain or the dataset.
        An HDF5 body is read by a child process of the daemon with at most
        `packing_read_max_bytes` of memory (default 1 GiB) and
        `packing_read_timeout_s` of time (default 30 s); one it cannot read
        within them is answered 422 on `body` naming the limit, e.g.
        `body: the HDF5 body could not be read within 1024 MiB of memory
        (packing_read_max_bytes)`.
      requestBody:
        required: true
        content:
          application/x-lammps-data:
            schema: {type: string}
          text/plain:
            schema: {type: string}
          application/x-hdf5:
            schema: {type: string, contentMediaType: application/x-hdf5}
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '201':
          description: Stored.
          headers:
            Location:
              description: /v1/packings/{id}
              schema: {type: string, examples: [/v1/packings/pk-0001]}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Packing'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '415': {$ref: '#/components/responses/UnsupportedMediaType'}
        '422': {$ref: '#/components/responses/ValidationFailed'}
        '503': {$ref: '#/components/responses/Unavailable'}
        '507': {$ref: '#/components/responses/InsufficientStorage'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '408': {$ref: '#/components/responses/RequestTimeout'}

  /v1/packings/{id}:
    parameters:
      - $ref: '#/components/parameters/PackingId'
    get:
      tags: [packings]
      operationId: getPacking
      summary: One packing's description
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: The packing.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Packing'}
        '404': {$ref: '#/components/responses/NotFound'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}
    delete:
      tags: [packings]
      operationId: deletePacking
      summary: Delete an uploaded packing
      description: |
        The owner or an admin removes an uploaded packing's file and row (a
        crash in between leaves it whole or gone).  A packing a sweep
        prepared goes with its job (purge the job): 409.  Queued sweeps that
        name it will fail with "no packing".
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '200':
          description: Deleted.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/PackingPurged'}
        '404': {$ref: '#/components/responses/NotFound'}
        '409': {$ref: '#/components/responses/Conflict'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}

  /v1/packings/{id}.h5:
    parameters:
      - $ref: '#/components/parameters/PackingId'
    get:
      tags: [packings]
      operationId: getPackingHdf5
      summary: The packing as an HDF5 file
      description: |
        Streamed from the stored file, with Content-Length and the file's
        SHA-256 in `X-Content-SHA256`.  The file has one group, `/packing`,
        which `POST /v1/packings` accepts back as it is.  One byte range
        may be asked for, as for a job's result.h5.
      parameters:
        - $ref: '#/components/parameters/Range'
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: The HDF5 file.
          headers:
            Content-Length:
              schema: {type: integer}
            Accept-Ranges: {$ref: '#/components/headers/AcceptRanges'}
            X-Content-SHA256: {$ref: '#/components/headers/ContentSha256'}
            Content-Disposition:
              schema: {type: string, examples: ['attachment; filename="pk-0001.h5"']}
          content:
            application/x-hdf5:
              schema: {type: string, contentMediaType: application/x-hdf5}
        '206': {$ref: '#/components/responses/PartialHdf5'}
        '404': {$ref: '#/components/responses/NotFound'}
        '416': {$ref: '#/components/responses/RangeNotSatisfiable'}
        '500': {$ref: '#/components/responses/Internal'}
    head:
      tags: [packings]
      operationId: headPackingHdf5
      summary: The headers of the packing's HDF5 file, without the file
      parameters:
        - $ref: '#/components/parameters/Range'
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: The file's headers.
          headers:
            Content-Length:
              schema: {type: integer}
            Accept-Ranges: {$ref: '#/components/headers/AcceptRanges'}
            X-Content-SHA256: {$ref: '#/components/headers/ContentSha256'}
        '206':
          description: The headers of the range's answer.
          headers:
            Content-Range: {$ref: '#/components/headers/ContentRange'}
        '404': {$ref: '#/components/responses/NotFound'}
        '416': {$ref: '#/components/responses/RangeNotSatisfiable'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}

  /v1/health:
    get:
      tags: [system]
      operationId: getHealth
      summary: Liveness and load
      security: []
      description: |
        Public (what a supervisor polls); a token in its query string is still
        refused (401).  503 with `status` `degraded` when the data directory
        cannot take what the daemon accepts (`disk.status`): not writable,
        under `min_free_bytes` free (default 256 MiB), no longer the
        directory or database the daemon opened (deleted or replaced), or
        job outcomes the store has not taken yet.  Submissions and uploads
        are refused meanwhile (503, or 507 for low space) and no queued job
        starts.
      responses:
        '200':
          description: The daemon is serving and its data directory is sound.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Health'}
        '503':
          description: Degraded; `disk.message` says why (it names no server path).
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Health'}
              example: {status: degraded, workers: 2, workers_busy: 0, queue_depth: 3, disk: {status: low_space, free_bytes: 1048576, min_free_bytes: 268435456, message: "the data directory's file system has 1048576 bytes free, under min_free_bytes = 268435456"}}
        '401': {$ref: '#/components/responses/Unauthorized'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}

  /v1/version:
    get:
      tags: [system]
      operationId: getVersion
      summary: Daemon version and the kinds it accepts over HTTP
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: Version.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/Version'}
        '413': {$ref: '#/components/responses/TooLarge'}
        '400': {$ref: '#/components/responses/MalformedRequest'}

  /v1/openapi.yaml:
    get:
      tags: [system]
      operationId: getOpenApi
      summary: This document
      description: The OpenAPI document the daemon was built with (embedded at build time).
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '200':
          description: The document.
          content:
            application/yaml:
              schema: {type: string}
        '500': {$ref: '#/components/responses/Internal'}

  /metrics:
    get:
      tags: [system]
      operationId: getMetrics
      summary: Prometheus metrics (text exposition format 0.0.4)
      description: |
        creepd_jobs{state}, creepd_queue_depth, creepd_workers,
        creepd_workers_busy, creepd_event_streams (open GET /v1/events
        streams), creepd_user_jobs{user,state} (each user's
        queued and running jobs), creepd_http_requests_total{route,status},
        creepd_http_request_duration_seconds{route} (histogram).
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '200':
          description: Metrics.
          content:
            text/plain:
              schema: {type: string}
        '413': {$ref: '#/components/responses/TooLarge'}
        '400': {$ref: '#/components/responses/MalformedRequest'}

  /v1/users:
    get:
      tags: [users]
      operationId: listUsers
      summary: Every user (admins)
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '200':
          description: The users, by id.
          content:
            application/json:
              schema:
                type: object
                additionalProperties: false
                required: [users]
                properties:
                  users:
                    type: array
                    items: {$ref: '#/components/schemas/User'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}
    post:
      tags: [users]
      operationId: addUser
      summary: Add a user (admins); its token is in this answer only
      requestBody:
        required: true
        content:
          application/json:
            schema:
              type: object
              additionalProperties: false
              required: [name]
              properties:
                name: {$ref: '#/components/schemas/UserName'}
                admin: {type: boolean, default: false}
            example: {name: alice}
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '201':
          description: Added.
          headers:
            Location:
              description: /v1/users/{name}
              schema: {type: string, examples: [/v1/users/alice]}
          content:
            application/json:
              schema: {$ref: '#/components/schemas/UserToken'}
        '400': {$ref: '#/components/responses/MalformedJson'}
        '409': {$ref: '#/components/responses/Conflict'}
        '422': {$ref: '#/components/responses/ValidationFailed'}
        '500': {$ref: '#/components/responses/Internal'}
        '408': {$ref: '#/components/responses/RequestTimeout'}

  /v1/users/{name}:
    parameters:
      - $ref: '#/components/parameters/UserNameParam'
    get:
      tags: [users]
      operationId: getUser
      summary: One user (admins)
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '200':
          description: The user.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/User'}
        '404': {$ref: '#/components/responses/NotFound'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}
    delete:
      tags: [users]
      operationId: revokeUser
      summary: Revoke the user's token (admins); the user and their jobs stay
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '200':
          description: The user, now without a token.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/User'}
        '404': {$ref: '#/components/responses/NotFound'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}

  /v1/users/{name}/token:
    parameters:
      - $ref: '#/components/parameters/UserNameParam'
    post:
      tags: [users]
      operationId: newUserToken
      summary: A new token for the user (admins); the old one stops working
      responses:
        '401': {$ref: '#/components/responses/Unauthorized'}
        '403': {$ref: '#/components/responses/Forbidden'}
        '200':
          description: The new token, in this answer only.
          content:
            application/json:
              schema: {$ref: '#/components/schemas/UserToken'}
        '404': {$ref: '#/components/responses/NotFound'}
        '500': {$ref: '#/components/responses/Internal'}
        '400': {$ref: '#/components/responses/MalformedRequest'}

components:
  parameters:
    UserNameParam:
      name: name
      in: path
      required: true
      description: A user name (`^[a-z_][a-z0-9_-]{0,31}$`); anything else is 404.
      schema: {$ref: '#/components/schemas/UserName'}
    JobId:
      name: id
      in: path
      required: true
      description: A positive integer job id (`^[1-9][0-9]{0,17}$`); anything else is 404.
      schema: {type: integer, minimum: 1, maximum: 999999999999999999}
    PackingId:
      name: id
      in: path
      required: true
      description: |
        A packing id: `pk-` and its number, zero-padded to at least 4 digits
        (`pk-0001`, `pk-12345`), exactly as creepd wrote it; anything else is
        404.
      schema: {type: string, pattern: '^pk-[0-9]{4,18}$', examples: [pk-0001]}

    Range:
      name: Range
      in: header
      required: false
      description: |
        One byte range of the file: `bytes=FIRST-LAST` (inclusive),
        `bytes=FIRST-` (to the end) or `bytes=-SUFFIX` (the last SUFFIX
        bytes).  A range past the end, reversed, several ranges or another
        unit are 416.
      schema: {type: string, pattern: '^bytes=', examples: ['bytes=1048576-']}

    ThetaDeg:
      name: theta_deg
      in: query
      required: true
      description: The inclination of one of the sweep's angles, in degrees.
      schema: {type: number, examples: [26]}
    PerturbationM:
      name: perturbation_m
      in: query
      required: false
      description: The angle's perturbation amplitude in metres (default 0).
      schema: {type: number, default: 0, examples: [0]}

  headers:
    AcceptRanges:
      description: Single byte ranges are served (`bytes`).
      schema: {type: string, enum: [bytes]}
    ContentSha256:
      description: SHA-256 of the whole file, 64 lowercase hex digits (a range's answer too).
      schema: {type: string, pattern: '^[0-9a-f]{64}$'}
    ContentRange:
      description: The range served and the file's size, `bytes FIRST-LAST/SIZE`; a 416 has `bytes */SIZE`.
      schema: {type: string, examples: ['bytes 0-99/52014']}

  securitySchemes:
    bearer:
      type: http
      scheme: bearer
      description: |
        A creepd user's token, `creepd_` and 64 hex digits (`creepd user add
        NAME`, `creepd user token NAME`).  Never in the query string.

  responses:
    Unauthorized:
      description: No valid token (code `unauthorized`); the same answer for a missing, malformed, unknown or revoked one.
      headers:
        WWW-Authenticate:
          schema: {type: string, examples: ['Bearer realm="creepd"']}
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: unauthorized, message: "a valid token is required: Authorization: Bearer TOKEN"}}
    Forbidden:
      description: "The caller may not do this (code `forbidden`): an admin route, `owner=` from a user, cancelling a job only shared with them; or (code `forbidden_origin`) a state-changing request whose `Origin` header is not in `allowed_origins`."
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: forbidden, message: "/metrics is for admins only"}}
    MalformedJson:
      description: The body is not valid JSON (code `malformed_json`), or the request's head breaks HTTP's framing rules (code `malformed_request`, see MalformedRequest).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: malformed_json, message: "request body is not valid JSON: '[' or '{' expected near 'x' (line 1, column 1)"}}
    MalformedRequest:
      description: |
        The request's head breaks HTTP's framing rules (code
        `malformed_request`; the message names the rule): Content-Length
        with Transfer-Encoding, more than one Content-Length, a space before
        a header's colon, no Host, bare LF, line folding.  The connection is
        closed.
        A chunked body that breaks the chunked coding (a size that is not
        hexadecimal or passes 64 bits, no CRLF after a chunk's data, a bad
        extension or trailer) gets the same code, the message starting
        `malformed chunked body:` and naming the rule.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: malformed_request, message: "malformed request: more than one Content-Length (\"40\")"}}
    RequestTimeout:
      description: The request body did not arrive within `body_timeout_s` of its head (code `request_timeout`); the connection is closed.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: request_timeout, message: "the request body did not arrive within 300 s of its head (body_timeout_s)"}}
    NotFound:
      description: No such job, packing or route, or one of another user's (code `not_found`).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: not_found, message: "no job 42"}}
    MethodNotAllowed:
      description: Known path, wrong method (code `method_not_allowed`); the Allow header lists the methods.
      headers:
        Allow:
          schema: {type: string, examples: ['GET, POST']}
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    Conflict:
      description: The job is not in a state that allows this (code `conflict`).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: conflict, message: "job 42 is succeeded; only queued or running jobs can be cancelled"}}
    TooLarge:
      description: The body exceeds the limit (code `payload_too_large`); a chunked body as soon as a chunk's size passes it.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    UnsupportedMediaType:
      description: Content-Type is not application/json (code `unsupported_media_type`).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
    ValidationFailed:
      description: |
        The JSON is well formed but breaks a rule (code `validation_failed`);
        `field` is the JSON path (`params.flux_law.beta`, `priority`) or the
        query parameter (`limit`).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: validation_failed, message: "params.flux_law.beta: must be > 0, got -1", field: params.flux_law.beta}}
    Unavailable:
      description: |
        The daemon is shutting down, or (a submission, with Retry-After) the
        server's queue holds `max_queued_jobs` jobs (code `unavailable`;
        `limit` and `limit_value` then name the limit), or (a packing
        upload, with Retry-After) `max_concurrent_uploads` uploads are being
        received or checked, or (with Retry-After) the data directory is
        not writable, has been deleted or replaced, or the store still
        refuses a job's outcome: health is `degraded` (GET /v1/health) and
        nothing is accepted until it is sound again.
      headers:
        Retry-After:
          description: Seconds to wait before submitting again (a full queue, busy uploads).
          schema: {type: integer, minimum: 1, examples: [30]}
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: unavailable, message: "the queue is full: 100 jobs queued, the server's limit of max_queued_jobs = 100; submit again later", limit: max_queued_jobs, limit_value: 100}}
    TooManyRequests:
      description: |
        Over one of the caller's quotas (code `too_many_requests`):
        `queued_jobs` (their queued jobs) or `submissions_per_minute`;
        `limit` names it and `limit_value` is its value.
      headers:
        Retry-After:
          description: Seconds to wait before submitting again.
          schema: {type: integer, minimum: 1, examples: [30]}
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: too_many_requests, message: "you have 10 jobs queued, your limit of queued_jobs = 10; submit again when some have started", limit: queued_jobs, limit_value: 10}}
    InsufficientStorage:
      description: |
        The caller's results and uploads hold their `stored_bytes` quota
        (code `insufficient_storage`); purging jobs frees it.  Or the data
        directory's file system has fewer than `min_free_bytes` free
        (`limit` `min_free_bytes`, default 268435456): nothing is accepted
        until space is freed.
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: insufficient_storage, message: "your results and uploads hold 1073741824 bytes, at or over your limit of stored_bytes = 1073741824; purge some (DELETE /v1/jobs/{id}?purge=true)", limit: stored_bytes, limit_value: 1073741824}}
    Gone:
      description: The job's result was purged by retain_days; the job is a tombstone (code `gone`).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: gone, message: "the result of job 42 was purged (retain_days); the job's row is kept"}}
    PartialHdf5:
      description: The requested byte range of the file.
      headers:
        Content-Length:
          schema: {type: integer}
        Content-Range: {$ref: '#/components/headers/ContentRange'}
        Accept-Ranges: {$ref: '#/components/headers/AcceptRanges'}
        X-Content-SHA256: {$ref: '#/components/headers/ContentSha256'}
      content:
        application/x-hdf5:
          schema: {type: string, contentMediaType: application/x-hdf5}
    LammpsText:
      description: The file.
      headers:
        Content-Length:
          schema: {type: integer}
        Accept-Ranges: {$ref: '#/components/headers/AcceptRanges'}
        X-Content-SHA256: {$ref: '#/components/headers/ContentSha256'}
        Content-Disposition:
          schema: {type: string, examples: ['attachment; filename="job-42-theta26-A0.data"']}
      content:
        text/plain:
          schema: {type: string}
    PartialLammpsText:
      description: The requested byte range of the file.
      headers:
        Content-Range: {$ref: '#/components/headers/ContentRange'}
        X-Content-SHA256: {$ref: '#/components/headers/ContentSha256'}
      content:
        text/plain:
          schema: {type: string}
    NoSuchAngle:
      description: No such job (or another user's), or the sweep has no such angle (code `not_found`, field `theta_deg`).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: not_found, message: "the sweep has no angle theta_deg=11, perturbation_m=0", field: theta_deg}}
    NoFinalState:
      description: The job has no result, is not a dem_sweep, or the angle kept no final state (code `conflict`).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: conflict, message: "a landscape job has no DEM final states: only dem_sweep jobs have them"}}
    RangeNotSatisfiable:
      description: The Range cannot be served (code `range_not_satisfiable`, field `Range`).
      headers:
        Content-Range: {$ref: '#/components/headers/ContentRange'}
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}
          example: {error: {code: range_not_satisfiable, message: 'Range "bytes=99999-": one range bytes=FIRST-LAST, FIRST- or -SUFFIX within the file''s 52014 bytes is served', field: Range}}
    Internal:
      description: A server-side failure (code `internal_error` or `io_error`).
      content:
        application/json:
          schema: {$ref: '#/components/schemas/Error'}

  schemas:
    Error:
      type: object
      additionalProperties: false
      required: [error]
      properties:
        error:
          type: object
          additionalProperties: false
          required: [code, message]
          properties:
            code:
              type: string
              description: |
                Machine-readable: unauthorized, forbidden, malformed_json, not_found, method_not_allowed,
                conflict, payload_too_large, unsupported_media_type,
                validation_failed, gone, too_many_requests, unavailable,
                insufficient_storage, range_not_satisfiable, internal_error, io_error;
                from the HTTP layer malformed_request, forbidden_origin,
                request_timeout, headers_too_large, http_version_not_supported.
                In a job's `error` (a failed run) also cancelled,
                no_steady_state, out_of_memory, interrupted.
            message: {type: string, description: 'Human-readable, names the field: "FIELD: RULE".'}
            field: {type: string, description: 'JSON path of the offending field, or the query parameter name.'}
            limit:
              type: string
              description: The quota or limit a 429, 503 or 507 answers for.
              enum: [queued_jobs, stored_bytes, submissions_per_minute, max_queued_jobs,
                     max_event_streams, max_event_streams_per_user]
            limit_value: {type: integer, minimum: 0, description: "That limit's value."}

    JobPurged:
      type: object
      additionalProperties: false
      required: [id, purged]
      properties:
        id: {type: integer, minimum: 1}
        purged: {type: boolean, const: true}

    PackingPurged:
      type: object
      additionalProperties: false
      required: [id, purged]
      properties:
        id: {type: string, pattern: '^pk-[0-9]{4,}$'}
        purged: {type: boolean, const: true}

    UserName:
      type: string
      pattern: '^[a-z_][a-z0-9_-]{0,31}$'
      examples: [alice]

    User:
      type: object
      additionalProperties: false
      required: [name, admin, active, created_at]
      properties:
        name: {$ref: '#/components/schemas/UserName'}
        admin: {type: boolean}
        active: {type: boolean, description: 'false once the token is revoked (until a new one).'}
        created_at: {type: string, format: date-time}

    UserToken:
      type: object
      additionalProperties: false
      required: [name, admin, token]
      properties:
        name: {$ref: '#/components/schemas/UserName'}
        admin: {type: boolean}
        token:
          type: string
          pattern: '^creepd_[0-9a-f]{64}$'
          description: The bearer token, shown only in this answer (stored as its SHA-256).

    JobState:
      type: string
      enum: [queued, running, succeeded, failed, cancelled]

    Submission:
      type: object
      additionalProperties: false
      required: [kind]
      properties:
        kind:
          type: string
          description: A kind listed by GET /v1/version (landscape, flux_fit, ...).
        name:
          type: [string, 'null']
          maxLength: 200
          description: Free label, at most 200 characters.
        priority:
          type: integer
          minimum: -100
          maximum: 100
          default: 0
          description: Higher runs first; equal priorities run oldest first.
        reuse:
          type: boolean
          default: false
          description: |
            Answer from a succeeded job with the same spec_hash if one exists
            that the submitter can read (their own, a shared one, or any for
            an admin).
        shared:
          type: boolean
          default: false
          description: Make the job (spec, progress, result) readable by every user; only its owner and admins cancel it.
        after:
          type: array
          maxItems: 64
          description: |
            Jobs this one waits for: it stays queued (out of the queue order,
            `queue_position` null) until each has succeeded, and fails with
            error code `dependency_failed` (field `after`) if one fails or is
            cancelled.  An entry is an existing job's id that the submitter
            can read (not failed or cancelled), or, in an array submission,
            `{"array_index": N}` for another element.  Entries are distinct;
            a cycle among array elements is answered 422.  Not with `reuse`.
          items:
            oneOf:
              - {type: integer, minimum: 1}
              - type: object
                additionalProperties: false
                required: [array_index]
                properties:
                  array_index: {type: integer, minimum: 0, maximum: 99}
        preset:
          type: string
          description: |
            A named parameter set of the kind; fields in params override it
            (objects merge key by key; the kind's rules then apply to the
            result as to any spec).  An unknown name is answered 422 on
            `preset`, listing the kind's names.  landscape: `ocr-fig5`,
            `santa-ynez-figS7`; flux_fit: `table-s1-yoo2007`,
            `table-s1-gabet2003`, `table-s1-martin2000a`,
            `table-s1-martin2000b`, `table-s1-roering1999`; dem_sweep:
            `paper-fig2` (the paper's system, for a cluster: refused for its
            cost under small limits), `paper-fig2-small` (docs/sweep.md,
            "Presets").  Each kind's JSON Schema lists its names as an enum.
          examples: [ocr-fig5, paper-fig2-small]
        params:
          type: object
          description: |
            The kind's parameters (see the kind's JSON Schema in schemas/;
            dem_sweep: DemSweepSubmission, schemas/dem_sweep.schema.json).

    Progress:
      type: object
      additionalProperties: false
      required: [fraction, message, eta_s]
      description: |
        A dem_sweep also reports `phase`, `workers` and one entry per angle run
        in `angles` (what creepctl draws its per-angle bars from); other kinds
        report only the three required fields.
      properties:
        fraction: {type: number, minimum: 0, maximum: 1}
        message: {type: string}
        eta_s:
          type: [number, 'null']
          minimum: 0
          description: |
            Estimated seconds to completion from the measured rate; null when
            unknown.  A sweep's is the steps left in all its angles over the
            measured step rate of the angles running at once.
        phase:
          type: string
          enum: [preparing, running, writing, done]
          description: dem_sweep only.
        workers:
          type: integer
          minimum: 0
          description: dem_sweep only; angles run at once (the worker slots it was granted, 0 while preparing).
        angles:
          type: array
          description: dem_sweep only; one entry per (theta, perturbation amplitude) run, theta-major.
          items: {$ref: '#/components/schemas/AngleProgress'}

    AngleProgress:
      type: object
      additionalProperties: false
      required: [theta_deg, fraction]
      properties:
        theta_deg: {type: number, minimum: 0, exclusiveMaximum: 60}
        perturbation_m: {type: number, minimum: 0}
        fraction: {type: number, minimum: 0, maximum: 1}
        eta_s:
          type: [number, 'null']
          minimum: 0
          description: Seconds left for this angle at its measured rate (0 when done; absent when not known).
        state: {type: string, enum: [pending, running, done, failed, cancelled]}
        message: {type: string}
        step: {type: integer, minimum: 0}
        steps: {type: integer, minimum: 0}
        steps_per_s: {type: [number, 'null'], minimum: 0}
        wall_s: {type: number, minimum: 0}

    JobLinks:
      type: object
      additionalProperties: false
      required: [self, result, result_h5]
      properties:
        self: {type: string, examples: [/v1/jobs/42]}
        result: {type: string, examples: [/v1/jobs/42/result]}
        result_h5: {type: string, examples: [/v1/jobs/42/result.h5]}

    JobError:
      type: [object, 'null']
      additionalProperties: false
      required: [code, message]
      properties:
        code: {type: string}
        message: {type: string}
        field: {type: string}

    Timestamp:
      type: [string, 'null']
      format: date-time
      examples: ['2024-05-01T12:34:56.789Z']

    JobSummary:
      description: A job as listed (no spec, no params).
      type: object
      additionalProperties: false
      required: [id, kind, name, priority, state, progress, created_at, started_at,
                 finished_at, spec_hash, error, reused_from, owner, shared, links]
      properties:
        id: {type: integer, minimum: 1}
        kind: {type: string}
        name: {type: [string, 'null']}
        priority: {type: integer, minimum: -100, maximum: 100}
        state: {$ref: '#/components/schemas/JobState'}
        progress: {$ref: '#/components/schemas/Progress'}
        created_at: {$ref: '#/components/schemas/Timestamp'}
        started_at: {$ref: '#/components/schemas/Timestamp'}
        finished_at: {$ref: '#/components/schemas/Timestamp'}
        spec_hash:
          type: string
          pattern: '^[0-9a-f]{64}$'
          description: SHA-256 of the canonical JSON of {"kind", "params"} (sorted keys, shortest round-trip numbers).
        error: {$ref: '#/components/schemas/JobError'}
        reused_from: {type: [integer, 'null'], minimum: 1}
        owner:
          type: [string, 'null']
          description: The user who submitted the job (null only for a job from before users existed that no admin adopted).
        shared: {type: boolean, description: 'Readable by every user ("shared": true at submission).'}
        purged_at:
          $ref: '#/components/schemas/Timestamp'
          description: When retain_days purged the result (a tombstone; its result routes answer 410); null otherwise.
        links: {$ref: '#/components/schemas/JobLinks'}

    Job:
      description: A job, with the spec as submitted and the canonical params.
      type: object
      additionalProperties: false
      required: [id, kind, name, priority, state, progress, created_at, started_at,
                 finished_at, spec, params, spec_hash, error, reused_from, owner, shared, links,
                 after, queue_position]
      properties:
        id: {type: integer, minimum: 1}
        kind: {type: string}
        name: {type: [string, 'null']}
        priority: {type: integer, minimum: -100, maximum: 100}
        state: {$ref: '#/components/schemas/JobState'}
        progress: {$ref: '#/components/schemas/Progress'}
        created_at: {$ref: '#/components/schemas/Timestamp'}
        started_at: {$ref: '#/components/schemas/Timestamp'}
        finished_at: {$ref: '#/components/schemas/Timestamp'}
        spec:
          type: object
          description: The submission as received.
        params:
          type: object
          description: Canonical params (preset applied, defaults filled) as run and hashed.
        spec_hash: {type: string, pattern: '^[0-9a-f]{64}$'}
        error: {$ref: '#/components/schemas/JobError'}
        reused_from: {type: [integer, 'null'], minimum: 1}
        owner:
          type: [string, 'null']
          description: The user who submitted the job (null only for a job from before users existed that no admin adopted).
        shared: {type: boolean, description: 'Readable by every user ("shared": true at submission).'}
        purged_at:
          $ref: '#/components/schemas/Timestamp'
          description: When retain_days purged the result (a tombstone; its result routes answer 410); null otherwise.
        links: {$ref: '#/components/schemas/JobLinks'}
        after:
          type: array
          items: {type: integer, minimum: 1}
          description: The jobs this one waits for ("after" at submission); empty if none.
        queue_position:
          type: [integer, 'null']
          minimum: 1
          description: |
            A queued job's place: 1 + the queued jobs (everyone's) before it
            in priority-then-age order.  Fair share may start another user's
            job first, so it is where the job stands, not a promise.  Null
            unless queued, and while it waits for a job named in `after`.

    JobBatch:
      description: The jobs of an array submission, in the array's order.
      type: object
      additionalProperties: false
      required: [jobs]
      properties:
        jobs:
          type: array
          minItems: 1
          items: {$ref: '#/components/schemas/Job'}

    JobList:
      type: object
      additionalProperties: false
      required: [jobs, next_cursor, users]
      properties:
        jobs:
          type: array
          items: {$ref: '#/components/schemas/JobSummary'}
        next_cursor: {type: [string, 'null']}
        users:
          description: |
            Queued and running jobs per user, over all pages: the caller's
            own, or (an admin) every user's with any, or the `owner`'s.
          type: array
          items:
            type: object
            additionalProperties: false
            required: [user, queued, running]
            properties:
              user: {type: string}
              queued: {type: integer, minimum: 0}
              running: {type: integer, minimum: 0}

    Result:
      description: The kind's result (schemas/ documents each kind's shape) plus job_id.
      type: object
      required: [job_id, kind]
      properties:
        job_id: {type: integer, minimum: 1}
        kind: {type: string}
      additionalProperties: true

    Packing:
      description: A stored DEM packing.
      type: object
      additionalProperties: false
      required: [id, source, job_id, format, grains, mobile_grains, side_walls, box, d_min_m,
                 d_max_m, d_mean_m, bytes, sha256, created_at, links]
      properties:
        id: {type: string, pattern: '^pk-[0-9]{4,18}$', examples: [pk-0001]}
        source:
          type: string
          enum: [upload, sweep]
          description: upload (POST /v1/packings) or sweep (prepared by job `job_id`).
        job_id: {type: [integer, 'null'], minimum: 1}
        format:
          type: string
          enum: [lammps-data, hdf5]
          description: What was received; the stored file is always HDF5.
        grains: {type: integer, minimum: 1}
        mobile_grains: {type: integer, minimum: 1, description: Grains not of type 2 (the frozen base).}
        side_walls:
          type: [string, 'null']
          enum: [none, flat, rough, null]
          description: >-
            What the packing was built for in y: none (periodic), or between flat or rough
            side walls (a sweep's params.side_walls must match it). An HDF5 upload says so in
            its /packing side_walls attribute (none when absent); a LAMMPS data file is none.
            null only for a packing stored by an older creepd whose file could not be read
            when the daemon started.
        box:
          type: object
          additionalProperties: false
          required: [lo_m, hi_m, L_x_m, L_y_m, L_z_m]
          properties:
            lo_m: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
            hi_m: {type: array, items: {type: number}, minItems: 3, maxItems: 3}
            L_x_m: {type: number, exclusiveMinimum: 0}
            L_y_m: {type: number, exclusiveMinimum: 0}
            L_z_m: {type: number, exclusiveMinimum: 0}
        d_min_m: {type: number, exclusiveMinimum: 0}
        d_max_m: {type: number, exclusiveMinimum: 0}
        d_mean_m: {type: number, exclusiveMinimum: 0, description: Mean diameter of the mobile grains.}
        bytes: {type: integer, minimum: 1, description: Size of the stored HDF5 file.}
        sha256: {type: string, pattern: '^[0-9a-f]{64}$'}
        created_at: {$ref: '#/components/schemas/Timestamp'}
        links:
          type: object
          additionalProperties: false
          required: [self, h5]
          properties:
            self: {type: string, examples: [/v1/packings/pk-0001]}
            h5: {type: string, examples: [/v1/packings/pk-0001.h5]}

    DemSweepSubmission:
      description: |
        A dem_sweep submission: the envelope of Submission with the kind's
        params as schemas/dem_sweep.schema.json defines them (ranges, the
        rules between fields, defaults).  creepd checks every rule itself and
        answers 422 naming the field; the schema is for clients and editors.
      $ref: './dem_sweep.schema.json'

    Health:
      type: object
      additionalProperties: false
      required: [status, workers, workers_busy, queue_depth, disk]
      properties:
        status: {type: string, enum: [ok, degraded]}
        workers: {type: integer, minimum: 1}
        workers_busy: {type: integer, minimum: 0}
        queue_depth:
          type: [integer, 'null']
          minimum: 0
          description: Queued jobs; null when the store cannot be read (degraded only).
        disk:
          type: object
          additionalProperties: false
          required: [status, free_bytes, min_free_bytes]
          description: 'The data directory (docs/daemon.md, section "Faults: disk, signals, permissions").'
          properties:
            status: {type: string, enum: [ok, not_writable, low_space, replaced, outcomes_pending]}
            free_bytes: {type: integer, minimum: -1, description: 'Free bytes on its file system for creepd; -1: unknown.'}
            min_free_bytes: {type: integer, minimum: 0, description: The configured threshold (min_free_bytes).}
            message: {type: string, description: Why it is degraded; absent when ok.}

    Version:
      type: object
      additionalProperties: false
      required: [name, version, api, kinds]
      properties:
        name: {type: string, const: creepd}
        version: {type: string, examples: [0.1.0]}
        api: {type: string, const: v1}
        kinds:
          type: array
          items: {type: string}
          description: Kinds accepted over HTTP (CLI-only kinds such as `dem` are not listed).
