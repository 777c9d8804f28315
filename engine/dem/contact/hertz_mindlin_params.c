/*
** hertz_mindlin_params: the parameters of the hertz_mindlin law, their
** defaults, their one reader and checker, and their canonical JSON
** (contact.h).  The dem kind, the dem_sweep kind and the engine's
** dem_params_check all come here, so a contact the daemon accepts is one
** the engine runs.  schemas/dem.schema.json "contact" states the same rules
** (dem_sweep's schema refers to it); tests/sweep/test_contact_rules.py
** feeds the edge values to all of them.
*/
#include "contact.h"
#include "hertz_mindlin_impl.h"
#include "restitution.h"
#include "spec_reader.h"

/* Defaults: Table S2 of the paper; x_gammat 1.0 as the LAMMPS deck. */
#define DEFAULT_E_PA 5e10
#define DEFAULT_POISSON 0.45
#define DEFAULT_FRICTION 0.5
#define DEFAULT_RESTITUTION 0.01
#define DEFAULT_TANGENTIAL_DAMPING 1.0

/* k_n ~ E/(1 - nu^2), k_t ~ E/((2 - nu)(1 + nu)) and the Rayleigh time
** (G = E/(2(1 + nu))) need nu > -1; an isotropic solid has nu <= 0.5.
** -0.99 keeps the stiffnesses finite.  LAMMPS 29 Sep 2021 takes the range. */
#define POISSON_MIN -0.99
#define POISSON_MAX 0.5
#define E_PA_MAX 1e13
#define FRICTION_MAX 10.0
/* eta_t / eta_n; above ~1 the tangential damping needs a smaller step. */
#define TANGENTIAL_DAMPING_MAX 100.0

/* Slot i is dem_damping value i. */
static const char *const damping_names[] = {"coeff_restitution", "tsuji", NULL};

void dem_hm_default_params(dem_contact_params *p) {
  p->model = dem_law_hertz_mindlin.name;
  p->E_Pa = DEFAULT_E_PA;
  p->poisson = DEFAULT_POISSON;
  p->friction = DEFAULT_FRICTION;
  p->restitution = DEFAULT_RESTITUTION;
  p->damping = DEM_DAMPING_COEFF_RESTITUTION;
  p->tangential_damping = DEFAULT_TANGENTIAL_DAMPING;
  p->limit_damping = 0;
}

int dem_hm_read_params(const json_t *c, const char *path,
                       dem_contact_params *p, cr_error *err) {
  static const char *const keys[] = {"model", "E_Pa", "poisson", "friction",
                                     "restitution", "damping",
                                     "tangential_damping", "limit_damping",
                                     NULL};
  int damping = 0;
  dem_hm_default_params(p);
  if (cr_spec_no_unknown_keys(c, path, keys, err) ||
      cr_spec_number(c, path, "E_Pa", 0, p->E_Pa, &p->E_Pa, err) ||
      cr_spec_number(c, path, "poisson", 0, p->poisson, &p->poisson, err) ||
      cr_spec_number(c, path, "friction", 0, p->friction, &p->friction, err) ||
      cr_spec_number(c, path, "restitution", 0, p->restitution,
                     &p->restitution, err) ||
      cr_spec_enum(c, path, "damping", 0, damping_names[p->damping],
                   damping_names, &damping, err) ||
      cr_spec_number(c, path, "tangential_damping", 0, p->tangential_damping,
                     &p->tangential_damping, err) ||
      cr_spec_bool(c, path, "limit_damping", 0, p->limit_damping,
                   &p->limit_damping, err))
    return -1;
  p->damping = (dem_damping)damping;
  return dem_hm_check_params(p, path, err);
}

static int in_range(double v, double lo, double hi, const char *path,
                    const char *key, cr_error *err) {
  char f[CR_PATH_MAX];
  cr_path_key(f, path, key);
  return cr_rule_range(v, lo, hi, f, err);
}

/* coeff_restitution: the calibration (restitution.c) covers
** [DEM_RESTITUTION_MIN, 1]; tsuji: its polynomial takes any e in (0, 1]. */
static int check_restitution(const dem_contact_params *p, const char *path,
                             cr_error *err) {
  char f[CR_PATH_MAX];
  cr_path_key(f, path, "restitution");
  double e = p->restitution;
  if (p->damping == DEM_DAMPING_TSUJI) {
    if (e > 0 && e <= 1) return 0;
    return cr_error_set(err, CR_EINVAL, f,
                        "must be in (0, 1] with damping \"tsuji\", got %.15g",
                        e);
  }
  if (e >= DEM_RESTITUTION_MIN && e <= 1) return 0;
  return cr_error_set(err, CR_EINVAL, f,
                      "must be in [%g, 1] with damping \"coeff_restitution\" "
                      "(the range of its calibration; \"tsuji\" takes any "
                      "e > 0), got %.15g",
                      DEM_RESTITUTION_MIN, e);
}

int dem_hm_check_params(const dem_contact_params *p, const char *path,
                        cr_error *err) {
  char f[CR_PATH_MAX];
  cr_path_key(f, path, "E_Pa");
  if (cr_rule_gt(p->E_Pa, 0, f, err) || cr_rule_le(p->E_Pa, E_PA_MAX, f, err) ||
      in_range(p->poisson, POISSON_MIN, POISSON_MAX, path, "poisson", err) ||
      in_range(p->friction, 0, FRICTION_MAX, path, "friction", err))
    return -1;
  if (p->damping != DEM_DAMPING_COEFF_RESTITUTION &&
      p->damping != DEM_DAMPING_TSUJI) {
    cr_path_key(f, path, "damping");
    return cr_error_set(err, CR_EINVAL, f,
                        "must be \"coeff_restitution\" or \"tsuji\"");
  }
  if (check_restitution(p, path, err) ||
      in_range(p->tangential_damping, 0, TANGENTIAL_DAMPING_MAX, path,
               "tangential_damping", err))
    return -1;
  if (p->limit_damping != 0 && p->limit_damping != 1) {
    cr_path_key(f, path, "limit_damping");
    return cr_error_set(err, CR_EINVAL, f, "must be false or true");
  }
  return 0;
}

json_t *dem_hm_write_params(const dem_contact_params *p) {
  return json_pack("{s:s, s:f, s:f, s:f, s:f, s:s, s:f, s:b}", "model",
                   dem_law_hertz_mindlin.name, "E_Pa", p->E_Pa, "poisson",
                   p->poisson, "friction", p->friction, "restitution",
                   p->restitution, "damping",
                   damping_names[p->damping == DEM_DAMPING_TSUJI],
                   "tangential_damping", p->tangential_damping,
                   "limit_damping", p->limit_damping);
}
