/*
** landscape_presets: the named parameter sets of the landscape kind, and how
** a spec's params override them (the rule every kind's presets follow,
** engine/common/presets.h).  Values and their provenance (paper or assumed)
** are documented in docs/landscape.md; keep the two in step.
*/
#include "landscape_params.h"
#include "presets.h"

/* Fig. 5 and S8: Oregon Coast Range, 20 Myr of uplift from a flat start. */
static const char OCR_FIG5[] =
    "{\"length_m\": 40.0, \"cells\": 40, \"base_level_m\": 0.0,"
    " \"density_ratio\": 2.0,"
    " \"schedule\": [{\"duration_yr\": 2.0e7, \"uplift_m_per_yr\": 7.5e-5}],"
    " \"flux_law\": {\"type\": \"glassy\", \"S_c\": 0.5, \"q_sc_m2_per_yr\": 2.0e-3,"
    "               \"A\": 222.0, \"beta\": 2.5, \"creep_form\": \"zero_at_flat\"},"
    " \"initial\": {\"type\": \"flat\"}, \"scheme\": \"implicit\","
    " \"snapshots_yr\": [1.0e5, 1.0e6, 2.0e7], \"stop_at_steady\": false}";

/* Fig. S7: Santa Ynez Valley, 25 kyr of uplift then 16.5 kyr without. */
static const char SANTA_YNEZ_FIGS7[] =
    "{\"length_m\": 30.0, \"cells\": 40, \"base_level_m\": 0.0,"
    " \"density_ratio\": 2.0,"
    " \"schedule\": [{\"duration_yr\": 25000.0, \"uplift_m_per_yr\": 5.0e-4},"
    "              {\"duration_yr\": 16500.0, \"uplift_m_per_yr\": 0.0}],"
    " \"flux_law\": {\"type\": \"glassy\", \"S_c\": 0.513, \"q_sc_m2_per_yr\": 1.11e-4,"
    "               \"A\": 9010.0, \"beta\": 1.5, \"creep_form\": \"zero_at_flat\"},"
    " \"initial\": {\"type\": \"flat\"}, \"scheme\": \"implicit\","
    " \"snapshots_yr\": [25000.0, 41500.0], \"stop_at_steady\": false}";

/* A law of another type shares no parameters with the preset's law, and an
** initial profile or observed profile is one thing: those replace. */
static const char *const NAMES[] = {"ocr-fig5", "santa-ynez-figS7", NULL};
static const char *const TEXTS[] = {OCR_FIG5, SANTA_YNEZ_FIGS7};
static const char *const WHOLE[] = {"initial", "observed", NULL};
static const char *const TYPED[] = {"flux_law", NULL};
static const cr_preset_table TABLE = {NAMES, TEXTS, WHOLE, TYPED, cr_landscape_alias_sites};

json_t *cr_landscape_preset(const char *name) { return cr_preset_params(&TABLE, name); }

json_t *cr_landscape_apply_preset(const json_t *params, const char *preset,
                                  cr_error *err) {
  return cr_preset_apply(&TABLE, params, preset, err);
}
