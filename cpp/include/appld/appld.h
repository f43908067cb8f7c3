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
enum {
  APPLD_OK = 0,
  APPLD_ERR_INVALID = 1,  /* bad argument: the message names it */
  APPLD_ERR_FAILED = 2,   /* the request was valid but could not be met */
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
  int valid;          /* 0: zero command, `reason` says why */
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

/* Worlds: cells is width*height uint8, row-major, row index = y, non-zero = occupied. */
int appld_world_create(const uint8_t* cells, int32_t width, int32_t height, double resolution,
                       double origin_x, double origin_y, appld_world** out);
void appld_world_destroy(appld_world* world);
int appld_world_scan(const appld_world* world, const double* pose3, const appld_lidar_config* lidar,
                     uint64_t seed, double* ranges_out, int64_t n_ranges);

/* Planners: parameters ordered like the kind's spec. */
int appld_planner_create(const char* kind, appld_planner** out);
void appld_planner_destroy(appld_planner* planner);
int appld_planner_set_params(appld_planner* planner, const double* values, int64_t n);
/* One cycle from a scan: fresh costmap, Dijkstra toward the goal unless path_xy
 * (n_path x 2) is given, then the planner. */
int appld_planner_plan_scan(appld_planner* planner, const appld_scan* scan, const double* pose3,
                            const double* velocity2, const double* goal3, const double* path_xy,
                            int64_t n_path, appld_plan_result* out);
/* cdef-end */

#pragma GCC visibility pop

#ifdef __cplusplus
}
#endif

#endif /* APPLD_APPLD_H */
