/* Floor profile of the terrain role: piecewise-constant slope and rolling coefficient
 * along the travelled distance. Same rule as services/terrain/terrain_model.cpp. */
#ifndef COSIM_CYCLONE_FLOOR_H
#define COSIM_CYCLONE_FLOOR_H

#include <stddef.h>

typedef struct floor_segment {
  double start_m;
  double slope_rad;
  double rolling_coefficient;
} floor_segment;

/* The segment under position_m: the last one whose start_m <= position_m; positions before
 * the first start get the first one. `segments` must be non-empty and sorted by start_m. */
const floor_segment *floor_at(const floor_segment *segments, size_t count, double position_m);

/* Parses "START_M:SLOPE_RAD:MU" with strtod (17 significant digits give the exact double).
 * Returns NULL on success, else a static text naming the problem. */
const char *floor_parse_segment(const char *text, floor_segment *out);

#endif
