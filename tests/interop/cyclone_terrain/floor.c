#include "floor.h"

#include <math.h>
#include <stdlib.h>

const floor_segment *floor_at(const floor_segment *segments, size_t count, double position_m) {
  /* std::upper_bound(begin, end, x, x < start) over a sorted profile, then one back (or the
   * first segment): the last i with !(x < start_i). Written with the same comparison so a
   * NaN position also lands where the C++ model puts it (the last segment). */
  size_t lo = 0, n = count; /* binary search exactly as upper_bound does it */
  while (n > 0) {
    const size_t half = n / 2;
    if (position_m < segments[lo + half].start_m) {
      n = half;
    } else {
      lo += half + 1;
      n -= half + 1;
    }
  }
  return lo == 0 ? &segments[0] : &segments[lo - 1];
}

static const char *parse_field(const char **cursor, char terminator, double *value) {
  char *end = NULL;
  *value = strtod(*cursor, &end);
  if (end == *cursor) return "not a number";
  if (!isfinite(*value)) return "not a finite number"; /* underflow to a subnormal is fine */
  if (*end != terminator) return terminator == '\0' ? "trailing text" : "expected ':'";
  *cursor = terminator == '\0' ? end : end + 1;
  return NULL;
}

const char *floor_parse_segment(const char *text, floor_segment *out) {
  const char *cursor = text;
  const char *problem;
  if ((problem = parse_field(&cursor, ':', &out->start_m)) != NULL) return problem;
  if ((problem = parse_field(&cursor, ':', &out->slope_rad)) != NULL) return problem;
  if ((problem = parse_field(&cursor, '\0', &out->rolling_coefficient)) != NULL) return problem;
  if (!(fabs(out->slope_rad) < 1.57079632679489661923)) return "slope_rad must be in (-pi/2, pi/2)";
  if (!(out->rolling_coefficient >= 0.0)) return "rolling coefficient must be >= 0";
  return NULL;
}
