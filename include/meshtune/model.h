/* meshtune model layer: the gearbox description (plain data, SI units, filled by
 * io from the YAML config) and what follows from it without dynamics: stage
 * kinematics, the mesh list with torques and speeds, and the ISO 6336 rating of
 * every mesh. Drivetrain matrices come with the modal issue. */
#ifndef MESHTUNE_MODEL_H
#define MESHTUNE_MODEL_H

#include "meshtune/rating.h"

#define MT_MAX_STAGES 8
#define MT_MAX_MATERIALS 16
#define MT_MAX_MESHES (2 * MT_MAX_STAGES)
#define MT_MAX_EXT_SOURCES 4
#define MT_MAX_MODULES 64
#define MT_MAX_PROFILE_BINS 64
#define MT_NAME_LEN 64

typedef struct {
    char name[MT_NAME_LEN];
    mt_material m;
} mt_named_material;

typedef struct {
    int teeth;           /* as configured: positive, also for a ring */
    double x;            /* profile shift coefficient */
    double b;            /* face width, m */
    double bore;         /* m, 0 = solid */
    double k_mn;         /* tip alteration, m */
    double A_sne;        /* upper tooth thickness allowance, m (<= 0) */
    double Ra, Rz_root;  /* flank R_a and root R_z, m */
    double mass, inertia;/* kg, kg m^2; NaN = from geometry */
    double web_ratio, rim_ratio; /* gear body for C_R; 0 = solid */
    int material;        /* index into mt_gearbox.materials */
} mt_gear_cfg;

typedef enum { MT_STAGE_PARALLEL = 0, MT_STAGE_PLANETARY = 1 } mt_stage_kind;

/* Gear slots: parallel 0 pinion, 1 wheel; planetary 0 sun, 1 planet, 2 ring. */
enum { MT_PINION = 0, MT_WHEEL = 1, MT_SUN = 0, MT_PLANET = 1, MT_RING = 2 };

typedef struct {
    char name[MT_NAME_LEN];
    mt_stage_kind kind;
    int planets;
    double m_n, alpha_n, beta;  /* m, rad, rad */
    mt_rack rack;
    int grade;
    double tip_relief;          /* m; NaN = running-in value */
    double K_gamma;             /* NaN = by planet count */
    double K_v, K_Hbeta, K_Halpha;       /* NaN = compute */
    double f_pb, f_falpha, f_Hbeta;      /* m; NaN = ISO 1328 from grade */
    double centre_distance;     /* m; NaN = whatever the shifts give */
    double centre_tolerance;    /* m: given vs computed, and coaxiality */
    mt_gear_cfg gear[3];
    double carrier_mass, carrier_inertia;   /* kg, kg m^2 (planetary) */
    double bearing_k[3];        /* N/m: parallel pinion, wheel; planetary sun, planet, carrier */
    double shaft_k;             /* N m/rad: shaft from this stage's output to the next stage */
} mt_stage;

typedef enum { MT_REF_OUTPUT = 0, MT_REF_INPUT = 1 } mt_speed_ref;
typedef enum { MT_HUNT_WARN = 0, MT_HUNT_PENALIZE, MT_HUNT_REQUIRE } mt_hunting_rule;

typedef struct {
    double power;               /* W */
    mt_speed_ref reference;     /* which shaft the speeds are given for */
    double rated_speed, min_speed, max_speed; /* rpm */
    double K_A, life_h;
    /* speed profile: a histogram, or Weibull wind through a speed schedule */
    int n_bins;
    double bin_speed[MT_MAX_PROFILE_BINS], bin_share[MT_MAX_PROFILE_BINS];
    double weibull_scale, weibull_shape;      /* m/s, - */
    double cut_in_wind, rated_wind, cut_out_wind; /* m/s */
} mt_operating;

typedef struct {
    char file[MT_FILE_LEN];
    char label[MT_NAME_LEN];
    double window_lo, window_hi; /* Hz; NaN = the list's own range */
} mt_ext_source;

typedef struct {
    double ratio_tolerance;
    double helix_min, helix_max;    /* rad */
    double min_tip_thickness;       /* in m_n */
    double min_contact_ratio, min_overlap_ratio;
    double sliding_tolerance;       /* |zeta_1 - zeta_2| allowed */
    int teeth_min, teeth_max;
    int n_modules;
    double modules[MT_MAX_MODULES]; /* m */
    mt_hunting_rule hunting;
    double required_margin;         /* rated separation, relative */
    int harmonics;
} mt_search_cfg;

typedef struct {
    char name[MT_NAME_LEN];
    char description[256];
    mt_operating op;
    double nu40;
    double S_Hmin, S_Fmin, life_limit;
    int n_materials;
    mt_named_material materials[MT_MAX_MATERIALS];
    int n_stages;
    mt_stage stages[MT_MAX_STAGES];  /* from the rotor to the generator */
    double rotor_inertia, main_shaft_k, generator_inertia, coupling_k;
    int n_ext;
    mt_ext_source ext[MT_MAX_EXT_SOURCES];
    mt_search_cfg search;
} mt_gearbox;

/* Default search settings (issue text and DESIGN.md): ratio 1 %, helix 5..30 deg,
 * tip >= 0.25 m_n, eps_alpha >= 1.1, eps_beta >= 1, DIN 780 series I and II. */
void mt_search_defaults(mt_search_cfg *s);

/* Load sharing factor for N equally spaced planets without a measured value
 * (AGMA 6123-B06 Table 8 / IEC 61400-4, application level 1). */
double mt_default_K_gamma(int planets);

typedef enum { MT_MESH_KIND_PARALLEL, MT_MESH_KIND_SUN_PLANET, MT_MESH_KIND_PLANET_RING } mt_mesh_role;

typedef struct {
    char name[2 * MT_NAME_LEN];  /* e.g. "hss pinion/wheel" */
    int stage;
    mt_mesh_role role;
    const char *gear_name[2];    /* "pinion", "wheel", "sun", "planet", "ring" */
    mt_pair_spec spec;
    mt_pair_geom geom;
    mt_rating rating;
    mt_rating_input input;
    double n_abs[2];             /* absolute speeds of the two gears at rated, rpm */
    double mesh_frequency;       /* Hz at rated speed */
} mt_mesh;

typedef struct {
    double ratio[MT_MAX_STAGES];       /* stage speed ratio, output over input */
    double total_ratio;
    double n_in[MT_MAX_STAGES], n_out[MT_MAX_STAGES]; /* rpm at rated */
    double T_in[MT_MAX_STAGES];        /* N m at rated */
    double rotor_speed, generator_speed;
    int n_meshes;
    mt_mesh mesh[MT_MAX_MESHES];
} mt_gearbox_rating;

/* Checks the gearbox as a whole (coaxial planetary meshes, assembly and neighbour
 * conditions, given centre distances held, geometry that exists). On failure the
 * error's path names the offending field (stages[1].ring.teeth). */
mt_status mt_gearbox_check(const mt_gearbox *gb, mt_error *err);

/* Kinematics and ISO 6336 rating of every mesh at rated power and speed. */
mt_status mt_gearbox_rate(const mt_gearbox *gb, mt_gearbox_rating *out, mt_error *err);

/* The pair of a stage's mesh as the geometry layer sees it (ring as negative z). */
mt_status mt_stage_pair(const mt_gearbox *gb, int stage, mt_mesh_role role, mt_pair_spec *spec,
                        mt_error *err);

#endif
