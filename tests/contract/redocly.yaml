# Redocly CLI configuration for the contract test `contract_openapi_lint`:
# the recommended ruleset; an error fails the test, warnings are printed.
extends:
  - recommended
# security-defined passes: the document's global `security` (bearer) covers
# every operation, and GET /v1/health says `security: []` (public).
