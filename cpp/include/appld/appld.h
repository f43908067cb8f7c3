/* The plain-C interface of libappld_planner: the only thing other languages bind.
 *
 * Opaque handles with create/destroy; every function that can fail returns an int
 * status (APPLD_OK = 0) and leaves a message for appld_last_error(), which is
 * thread-local. No C++ exception crosses this boundary. A handle is used by one
 * thread at a time; different handles may be used from different threads at once.
 * Arrays are pointer + length, row-major, float64 unless stated.
 *
 * The declarations between the cdef markers are plain C with no macros: the Python
 * binding reads them from this file, so this header is their single definition. */
#ifndef APPLD_APPLD_H
#define APPLD_APPLD_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#pragma GCC visibility push(default)

/* cdef-begin */
/* APPLD_ERR_INVALID covers every request these arguments cannot satisfy: a bad argument,
 * and also one the arguments make impossible (a goal the scan's costmap cannot reach, a
 * goal inside an obstacle, a model file that cannot be opened), since the caller fixes
 * both the same way. APPLD_ERR_INTERNAL is out of memory or a bug. 2 stays unassigned
 * so that codes compiled against earlier headers keep their meaning. */
enum {
  APPLD_OK = 0,
  APPLD_ERR_INVALID = 1, /* the message names the argument or what it makes impossible */
  APPLD_ERR_INTERNAL = 3
};

typedef struct appld_world appld_world;
typedef struct appld_planner appld_planner;

typedef struct {
  const char* name;
  double default_value;
  double lower;
  double upper;
  int integer;
} appld_param_spec;

typedef struct {
  int64_t rollouts;
  int64_t steps;
  int64_t footprint_checks;
  int64_t band_iterations;
  int64_t bubbles;
} appld_work;

typedef struct {
  double angle_min;
  double angle_increment;
  double range_min;
  double range_max;
  const double* ranges;
  int64_t n_ranges;
} appld_scan;

typedef struct {
  double fov;
  int32_t beams;
  double range_min;
  double range_max;
  double noise_std;
} appld_lidar_config;

/* Outcome of one planning cycle. */
typedef struct {
  double v;
  double omega;
  int valid; /* 0: zero command, `reason` says why */
  int goal_reached;
  const char* reason; /* static string, never freed */
  appld_work work;
} appld_plan_result;

const char* appld_last_error(void);
const char* appld_version(void);

/* Planner kinds ("dwa", "eband") and their parameter spaces. */
int32_t appld_planner_kind_count(void);
const char* appld_planner_kind_name(int32_t index); /* NULL when out of range */
int appld_planner_spec_size(const char* kind, int32_t* n_out);
int appld_planner_spec_get(const char* kind, int32_t index, appld_param_spec* out);
void appld_lidar_default(appld_lidar_config* out);
/* The angles a LiDAR's scans carry: the first beam's and the step between beams. */
int appld_lidar_geometry(const appld_lidar_config* lidar, double* angle_min_out,
                         double* angle_increment_out);
/* A named parameter preset of a planner, in spec order: "default" for every kind,
 * "expert" for "eband" (the paper's expert-tuned BWIBot values). */
int appld_planner_preset(const char* kind, const char* preset, double* values_out, int64_t n);

/* Robot profiles (robot_profile.hpp). Wherever a function takes `robot`, it is a built-in's
 * name ("jackal", "bwibot"), a profile as a JSON object (any key may be left out: ROS's own
 * defaults), or NULL / "" for the planner kind's built-in robot (the Jackal for "dwa", the
 * BWIBot for "eband"). */
/* The profile with every value explicit, as JSON: *length_out = its length; with out not
 * NULL, the text and a NUL are written there (capacity must hold both). kind may be NULL
 * when robot names one. */
int appld_robot_profile_json(const char* robot, const char* kind, char* out, int64_t capacity,
                             int64_t* length_out);
/* The kind's tuned space on that robot: the table's names, the robot's defaults, bounds
 * narrowed to the robot's own speed limits unless the profile sets them. */
int appld_robot_spec_size(const char* kind, const char* robot, int32_t* n_out);
int appld_robot_spec_get(const char* kind, const char* robot, int32_t index, appld_param_spec* out);
/* appld_planner_preset on that robot ("default": the robot's own values). */
int appld_robot_preset(const char* kind, const char* robot, const char* preset, double* values_out,
                       int64_t n);

/* Worlds: cells is width*height uint8, row-major, row index = y, non-zero = occupied. */
int appld_world_create(const uint8_t* cells, int32_t width, int32_t height, double resolution,
                       double origin_x, double origin_y, appld_world** out);
void appld_world_destroy(appld_world* world);
int appld_world_scan(const appld_world* world, const double* pose3, const appld_lidar_config* lidar,
                     uint64_t seed, double* ranges_out, int64_t n_ranges);

/* Planners: parameters ordered like the kind's spec. */
int appld_planner_create(const char* kind, appld_planner** out);
/* A planner for that robot: its padded footprint, fixed values and tuned space. */
int appld_planner_create_for(const char* kind, const char* robot, appld_planner** out);
void appld_planner_destroy(appld_planner* planner);
/* The footprint the planner plans with (padded), body frame: *n_out vertices; the first
 * min(*n_out, capacity) go to xy_out as (x, y) rows (xy_out may be NULL when capacity is 0). */
int appld_planner_footprint(const appld_planner* planner, double* xy_out, int64_t capacity,
                            int64_t* n_out);
int appld_planner_set_params(appld_planner* planner, const double* values, int64_t n);
/* One cycle from a scan: fresh costmap, Dijkstra toward the goal unless path_xy
 * (n_path x 2) is given, then the planner. */
int appld_planner_plan_scan(appld_planner* planner, const appld_scan* scan, const double* pose3,
                            const double* velocity2, const double* goal3, const double* path_xy,
                            int64_t n_path, appld_plan_result* out);
/* One cycle on a costmap the caller has (a move_base local costmap): lethal is width*height
 * uint8, row-major, row index = y, non-zero = lethal (costmap_2d's 254 cells); origin is
 * the world (x, y) of cell (0, 0)'s lower-left corner; path is n_path x path_cols
 * (2: x, y; 3: x, y, yaw) in the same frame, and its last point inside the grid is the
 * local goal. The planner inflates with its own inflation_radius and keeps its state
 * between calls; a new planner starts fresh. A negative v is a back-up. */
int appld_planner_plan_costmap(appld_planner* planner, const uint8_t* lethal, int32_t width,
                               int32_t height, double resolution, double origin_x, double origin_y,
                               const double* pose3, const double* velocity2, const double* path,
                               int64_t n_path, int32_t path_cols, appld_plan_result* out);
/* Forgets the state a planner keeps between cycles (e-band's band), so the next cycle
 * starts as on a new planner. */
int appld_planner_reset(appld_planner* planner);
/* The e-band planner's band after its last cycle: *n_out = number of bubbles, and the
 * first min(*n_out, capacity) of them written to out as rows (x, y, theta, expansion);
 * out may be NULL when capacity is 0. Empty (0) before the first cycle and after a reset.
 * APPLD_ERR_INVALID for a planner of another kind. */
int appld_planner_band(const appld_planner* planner, double* out, int64_t capacity, int64_t* n_out);
/* A demonstration's arrays (row-major float64; map uint8, may be NULL). */
typedef struct {
  const double* scan_times;
  int64_t n_scans;
  const double* ranges;
  int32_t beams;
  double angle_min;
  double angle_increment;
  double range_min;
  double range_max;
  const double* odom_times;
  int64_t n_odom;
  const double* poses;      /* n_odom x 3 */
  const double* velocities; /* n_odom x 2 */
  const double* cmd_times;
  int64_t n_cmds;
  const double* commands; /* n_cmds x 2 */
  const double* goal3;
  const uint8_t* map;
  int32_t map_width;
  int32_t map_height;
  double map_resolution;
  double map_origin_x;
  double map_origin_y;
} appld_demo;

typedef struct {
  double t0;
  double t1;
  double epsilon;
  double weight_v;
  double weight_omega;
  double controller_frequency;
  double jitter;
  uint64_t seed;
} appld_replay_options;

typedef struct appld_replay_cache appld_replay_cache;
typedef struct appld_replay_result appld_replay_result;

enum {
  APPLD_REPLAY_CYCLES = 0, /* n x 4: cycle start, publish time, v, omega */
  APPLD_REPLAY_MATCHED = 1 /* k x 3: command time, matched v, matched omega */
};

void appld_replay_options_default(appld_replay_options* out);
/* The cache depends on the planner kind and robot only through the planning footprint;
 * appld_replay_cache_create is the kind's built-in robot. */
int appld_replay_cache_create(const appld_demo* demo, const char* planner_kind,
                              appld_replay_cache** out);
int appld_replay_cache_create_for(const appld_demo* demo, const char* planner_kind,
                                  const char* robot, appld_replay_cache** out);
void appld_replay_cache_destroy(appld_replay_cache* cache);
/* The bytes appld_replay_cache_create would hold for `demo`, estimated from its sizes
 * without building anything (ReplayCache::estimateBytes): call it first to refuse a cache
 * too large for the machine. Invalid when the demonstration is. */
int appld_replay_cache_estimate(const appld_demo* demo, int64_t* bytes_out);
/* The bounds every demonstration is held to (DemonstrationLimits): seconds from the first
 * to the last stamp, beams per scan, samples per stream. */
void appld_demo_limits(double* max_duration_out, int32_t* max_beams_out, int64_t* max_samples_out);
/* The bounds every grid (world, costmap, static map) is held to: metres per cell and cells. */
void appld_grid_limits(double* min_resolution_out, double* max_resolution_out,
                       int64_t* max_cells_out);
int appld_replay_cache_memory(const appld_replay_cache* cache, int64_t* bytes_out);
/* Thread-safe for different planners on the same cache. */
int appld_bc_loss(const appld_replay_cache* cache, appld_planner* planner,
                  const appld_replay_options* options, double* loss_out, appld_work* work_out);
int appld_replay_run(const appld_replay_cache* cache, appld_planner* planner,
                     const appld_replay_options* options, appld_replay_result** out);
int appld_replay_result_loss(const appld_replay_result* result, double* loss_out);
int appld_replay_result_rows(const appld_replay_result* result, int32_t which, int64_t* rows_out);
int appld_replay_result_copy(const appld_replay_result* result, int32_t which, double* out,
                             int64_t rows);
void appld_replay_result_destroy(appld_replay_result* result);

/* The log-odds occupancy grid of a demonstration's scans at its replay poses, over every
 * pose and the goal plus `margin` (occupancy_grid.hpp); the demonstration's static map,
 * if any, is ignored. Cells are width*height, row-major, row index = y; origin is the world
 * (x, y) of cell (0, 0)'s outer corner. */
typedef struct {
  double resolution; /* m */
  double margin;     /* m */
  double l_occ;      /* log-odds added where a return ends */
  double l_free;     /* log-odds added where a beam passes */
  double l_min;      /* clamp */
  double l_max;
  double occupied_thresh; /* probability above this: occupied (100) */
  double free_thresh;     /* probability below this: free (0) */
} appld_occupancy_options;

typedef struct appld_occupancy appld_occupancy;

void appld_occupancy_options_default(appld_occupancy_options* out);
/* options may be NULL (the defaults). */
int appld_occupancy_create(const appld_demo* demo, const appld_occupancy_options* options,
                           appld_occupancy** out);
void appld_occupancy_destroy(appld_occupancy* grid);
/* Any output pointer may be NULL. */
int appld_occupancy_geometry(const appld_occupancy* grid, int32_t* width_out, int32_t* height_out,
                             double* resolution_out, double* origin_x_out, double* origin_y_out);
/* map_server's trinary values: 0 free, 100 occupied, 255 unknown; n = width*height. */
int appld_occupancy_trinary(const appld_occupancy* grid, uint8_t* out, int64_t n);
/* The log-odds of every cell (0: never observed); n = width*height. */
int appld_occupancy_log_odds(const appld_occupancy* grid, float* out, int64_t n);

/* Scan features for context prediction (see scan_features.hpp). */
int appld_scan_features(const double* ranges, int32_t beams, double range_min, double range_max,
                        int32_t bins, double clip, double* out);
/* The default feature spec: sectors, and the clip distance in metres (either may be NULL). */
void appld_feature_spec_default(int32_t* bins_out, double* clip_out);
/* The simulator: robot is a built-in's name or a profile as JSON (its body, base limits
 * and LiDAR; never NULL here: a world has no planner kind). */
typedef struct appld_sim appld_sim;
typedef struct appld_run appld_run;

typedef struct {
  double odom_rate;
  double scan_rate;
  double controller_frequency;
  double planner_frequency; /* move_base's: replan every 1/f s; 0 = only after a failed cycle */
  double epsilon;
  double time_limit;
  double goal_tolerance;
  double stuck_window;
  double stuck_distance;
  double jitter;
  uint64_t seed;
  int32_t replan_every_scan; /* 1: the path re-traced at every scan, as replay plans it */
  /* move_base (move_base.hpp): patience and oscillation in s and m; 0 timeout = never */
  double controller_patience;
  double planner_patience;
  double oscillation_timeout;
  double oscillation_distance;
  int32_t recovery_behavior_enabled;
  int32_t global_map; /* APPLD_GLOBAL_MAP_*: what the global planner plans on */
} appld_run_config;

enum {
  APPLD_GLOBAL_MAP_KNOWN = 0, /* the whole world map */
  APPLD_GLOBAL_MAP_SENSED = 1 /* a non-rolling costmap of the world's extent from the scans */
};
/* "known", "sensed"; NULL for another value. */
const char* appld_global_map_name(int32_t global_map);

enum {
  APPLD_RUN_ODOM = 0,       /* m x 6: t, x, y, yaw, v, omega */
  APPLD_RUN_COMMANDS = 1,   /* k x 3: t, v, omega at the wheels, per odometry tick */
  APPLD_RUN_SCAN_TIMES = 2, /* n x 1 */
  APPLD_RUN_RANGES = 3,     /* n x beams */
  APPLD_RUN_CYCLES = 4,     /* p x 6: cycle start, publish, v, omega, context, reason index */
  APPLD_RUN_RECOVERIES = 5  /* r x 3: start time, behavior, trigger (APPLD_RECOVERY_*) */
};

/* Recovery behaviours and what triggered them, as the RECOVERIES table codes them. */
enum {
  APPLD_RECOVERY_CONSERVATIVE_RESET = 0,
  APPLD_RECOVERY_ROTATE = 1,
  APPLD_RECOVERY_AGGRESSIVE_RESET = 2
};
enum {
  APPLD_TRIGGER_NONE = 0,
  APPLD_TRIGGER_PLANNING = 1,
  APPLD_TRIGGER_CONTROLLING = 2,
  APPLD_TRIGGER_OSCILLATION = 3
};
/* "conservative_reset", "rotate_recovery", "aggressive_reset"; NULL for another value. */
const char* appld_recovery_name(int32_t behavior);
/* "none", "planning", "controlling", "oscillation"; NULL for another value. */
const char* appld_trigger_name(int32_t trigger);

int appld_sim_create(const appld_world* world, const char* robot, appld_sim** out);
void appld_sim_destroy(appld_sim* sim);
int appld_sim_reset(appld_sim* sim, const double* pose3);
int appld_sim_step(appld_sim* sim, const double* cmd2, double dt);
int appld_sim_state(const appld_sim* sim, double* pose3_out, double* velocity2_out,
                    int32_t* collided_out);
int appld_sim_collides(const appld_sim* sim, const double* pose3, int32_t* collides_out);
int appld_sim_lidar(const appld_sim* sim, appld_lidar_config* out);
/* The circumscribed radius of the simulated robot's body (its collision footprint). */
int appld_sim_body_radius(const appld_sim* sim, double* radius_out);
int appld_sim_scan(const appld_sim* sim, uint64_t seed, double* ranges_out, int64_t n_ranges);

/* What appld_run_outcome reports. */
enum {
  APPLD_OUTCOME_SUCCESS = 0,
  APPLD_OUTCOME_COLLISION = 1,
  APPLD_OUTCOME_STUCK = 2,
  APPLD_OUTCOME_TIMEOUT = 3,
  APPLD_OUTCOME_ABORTED = 4 /* move_base gave up after its recovery behaviours */
};
/* "success", "collision", "stuck", "timeout", "aborted"; NULL for another value. */
const char* appld_outcome_name(int32_t outcome);

void appld_run_config_default(appld_run_config* out);
/* Closed loop from start to goal. With region_map (world-sized int32 grid: region index
 * per cell, -1 for none) and region_params (n_regions x n_params), every cycle uses the
 * parameters of the region under the robot (the planted demonstrator); without, the
 * planner's own parameters. */
int appld_sim_run(appld_sim* sim, appld_planner* planner, const double* start3, const double* goal3,
                  const appld_run_config* config, const int32_t* region_map,
                  const double* region_params, int32_t n_regions, appld_run** out);
int appld_run_outcome(const appld_run* run, int32_t* outcome_out, double* time_out);
/* Why the run ended; the string lives as long as the run. */
int appld_run_reason(const appld_run* run, const char** reason_out);
/* The planner reasons the CYCLES table's reason column indexes ("" = a plain command). */
int appld_run_reason_count(const appld_run* run, int32_t* count_out);
int appld_run_cycle_reason(const appld_run* run, int32_t index, const char** reason_out);
int appld_run_table_shape(const appld_run* run, int32_t which, int64_t* rows_out,
                          int64_t* cols_out);
int appld_run_table_copy(const appld_run* run, int32_t which, double* out, int64_t n_values);
int appld_run_scan_geometry(const appld_run* run, double* angle_min, double* angle_increment,
                            double* range_min, double* range_max);
void appld_run_destroy(appld_run* run);
/* Deployment: the tuned model file (written by Python's Model.save) and the adaptive
 * planner, which every cycle classifies the scan's context, filters it over the model's
 * window and plans with theta of the filtered context. An appld_model is immutable once
 * loaded; several adaptive planners (one per thread) may share it. */
typedef struct appld_model appld_model;
typedef struct appld_adaptive appld_adaptive;

int appld_model_load(const char* path, appld_model** out);
/* The same from the file's text (NUL-terminated JSON). */
int appld_model_parse(const char* json_text, appld_model** out);
void appld_model_destroy(appld_model* model);
/* kind_out points into the model: valid while it lives. */
int appld_model_planner_kind(const appld_model* model, const char** kind_out);
/* The model's robot profile as JSON (appld_robot_profile_json's conventions). */
int appld_model_robot_json(const appld_model* model, char* out, int64_t capacity,
                           int64_t* length_out);
int appld_model_context_count(const appld_model* model, int32_t* n_out);
int appld_model_window(const appld_model* model, int32_t* window_out);
int appld_model_beams(const appld_model* model, int32_t* beams_out);
/* The scan geometry the model was trained on (any output may be NULL). */
int appld_model_scan_geometry(const appld_model* model, double* angle_min, double* angle_increment,
                              double* range_min, double* range_max);
/* theta of a context in the planner's spec order; n must be the spec's size. */
int appld_model_context_params(const appld_model* model, int32_t context, double* values_out,
                               int64_t n);
/* The default theta and the no-context theta (one for the whole demonstration), likewise. */
int appld_model_default_params(const appld_model* model, double* values_out, int64_t n);
int appld_model_no_context_params(const appld_model* model, double* values_out, int64_t n);
/* name_out points into the model: valid while it lives. */
int appld_model_context_name(const appld_model* model, int32_t context, const char** name_out);
/* The classifier's scan features (either output may be NULL). */
int appld_model_feature_spec(const appld_model* model, int32_t* bins_out, double* clip_out);
/* The classifier's context for each of n_scans scans (n_scans x beams ranges, beams the
 * model's), with no mode filter: features from the model's feature spec and range limits,
 * then the forward pass, as the adaptive planner classifies every cycle. A
 * single-context model predicts 0. */
int appld_model_predict_scans(const appld_model* model, const double* ranges, int64_t n_scans,
                              int32_t beams, int32_t* contexts_out);
/* The same from n rows of finite features (n x bins, bins the model's feature spec's). */
int appld_model_predict_features(const appld_model* model, const double* features, int64_t n,
                                 int32_t bins, int32_t* contexts_out);
/* The mode filter over a sequence of predictions (context indices >= 0): out[i] is what a
 * fresh filter with this window (>= 1) reports after predictions[0..i]. */
int appld_mode_filter(const int32_t* predictions, int64_t n, int32_t window, int32_t* out);

int appld_adaptive_create(const appld_model* model, appld_adaptive** out);
void appld_adaptive_destroy(appld_adaptive* adaptive);
/* Forgets the filter and the switch count; back to theta of context 0. */
int appld_adaptive_reset(appld_adaptive* adaptive);
/* One context step on a scan's ranges (n must be the model's beam count): the raw
 * classifier prediction and the filtered context (after which theta is that context's).
 * Either output may be NULL. */
int appld_adaptive_classify(appld_adaptive* adaptive, const double* ranges, int64_t n,
                            int32_t* raw_context, int32_t* filtered_context);
/* context_out: -1 before the first step; switches_out: theta changes so far. */
int appld_adaptive_state(const appld_adaptive* adaptive, int32_t* context_out,
                         int64_t* switches_out);
/* One robot cycle: appld_adaptive_classify on the scan, then the same as
 * appld_planner_plan_scan with the adaptive planner's current theta. context_out may be NULL. */
int appld_adaptive_plan_scan(appld_adaptive* adaptive, const appld_scan* scan, const double* pose3,
                             const double* velocity2, const double* goal3, const double* path_xy,
                             int64_t n_path, appld_plan_result* out, int32_t* context_out);
/* Closed loop with a fresh adaptive planner of the model: before every planning cycle the
 * newest scan, if not yet seen, is classified and filtered, theta switched; the filtered
 * context is the CYCLES table's context column. The simulator's LiDAR must have the
 * model's beam count. */
int appld_sim_run_model(appld_sim* sim, const appld_model* model, const double* start3,
                        const double* goal3, const appld_run_config* config, appld_run** out);
/* cdef-end */

#pragma GCC visibility pop

#ifdef __cplusplus
}
#endif

#endif /* APPLD_APPLD_H */
