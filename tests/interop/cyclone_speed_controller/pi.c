/* The PI law of services/speed_controller/speed_controller_model.cpp, term for term (see
 * pi.h). Compiled without any flag that lets the compiler reorder or fuse floating-point
 * operations (C11, -ffp-contract=off, no -ffast-math): each line below is the IEEE
 * operation the C++ model does, in its order. */
#include "pi.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ------------------------------------------------------------------ the model */

double pi_target_speed(const pi_config *c, double time_s) {
  const double *times = c->profile_time_s;
  const double *speeds = c->profile_speed_mps;
  const size_t n = c->profile_time_count;
  if (time_s <= times[0]) return speeds[0];
  if (time_s >= times[n - 1]) return speeds[n - 1];
  /* std::upper_bound(times, times + n, time_s): the first point with time_s < t_i. */
  size_t next = 0, count = n;
  while (count > 0) {
    const size_t half = count / 2;
    if (time_s < times[next + half]) {
      count = half;
    } else {
      next += half + 1;
      count -= half + 1;
    }
  }
  const size_t i = next - 1; /* times[i] <= time_s < times[next] */
  if (c->interpolation == PI_HOLD) return speeds[i];
  /* v = v_i + (v_i+1 - v_i) (t - t_i) / (t_i+1 - t_i) */
  const double fraction = (time_s - times[i]) / (times[next] - times[i]);
  return speeds[i] + (speeds[next] - speeds[i]) * fraction;
}

pi_outputs pi_step(const pi_config *c, double *integral, double measured_speed_mps, double time_s,
                   double step_s) {
  pi_outputs out;
  out.target_speed_mps = pi_target_speed(c, time_s);
  /* e_k = v_target(t_k) - v_measured,k */
  out.error_mps = out.target_speed_mps - measured_speed_mps;
  out.integral = *integral;
  /* u_k = Kp e_k + I_k + d_ff, evaluated left to right as in C++ */
  const double unclamped_duty =
      c->proportional_gain * out.error_mps + *integral + c->feedforward_duty;
  /* std::clamp(u, lo, hi) of libstdc++: std::min(std::max(u, lo), hi), where
   * std::max(a, b) is (a < b ? b : a) and std::min(a, b) is (b < a ? b : a). */
  const double at_least = unclamped_duty < c->duty_min ? c->duty_min : unclamped_duty;
  out.duty = c->duty_max < at_least ? c->duty_max : at_least;
  /* I_k+1 = I_k + Ki dt e_k, skipped when it would push further into a held limit. */
  const bool deepens_upper = unclamped_duty >= c->duty_max && out.error_mps > 0.0;
  const bool deepens_lower = unclamped_duty <= c->duty_min && out.error_mps < 0.0;
  if (!deepens_upper && !deepens_lower) *integral += c->integral_gain * step_s * out.error_mps;
  return out;
}

/* ------------------------------------------------------------------ validation */

/* The value as the C++ model shows it in messages (an ostream of precision 12). */
static const char *show(double value, char buf[32]) {
  snprintf(buf, 32, "%.12g", value);
  return buf;
}

const char *pi_validate(const pi_config *c, char *problem, size_t size) {
  char a[32], b[32];
  const struct {
    const char *key;
    double value;
    bool unit_interval;
  } bounded[] = {{"proportional_gain", c->proportional_gain, false},
                 {"integral_gain", c->integral_gain, false},
                 {"duty_min", c->duty_min, true},
                 {"duty_max", c->duty_max, true}};
  for (size_t i = 0; i < sizeof bounded / sizeof bounded[0]; ++i) {
    const double v = bounded[i].value;
    if (!bounded[i].unit_interval && !(isfinite(v) && v >= 0.0)) {
      snprintf(problem, size, "%s: must be a finite number >= 0, got %s", bounded[i].key,
               show(v, a));
      return problem;
    }
    if (bounded[i].unit_interval && !(isfinite(v) && v >= 0.0 && v <= 1.0)) {
      snprintf(problem, size, "%s: must be a finite number in [0, 1], got %s", bounded[i].key,
               show(v, a));
      return problem;
    }
  }
  if (!(c->duty_max > c->duty_min)) {
    snprintf(problem, size, "duty_max: must be greater than duty_min (%s), got %s",
             show(c->duty_min, a), show(c->duty_max, b));
    return problem;
  }
  const double ff = c->feedforward_duty;
  if (!(isfinite(ff) && ff >= 0.0 && ff <= 1.0)) {
    snprintf(problem, size, "feedforward_duty: must be a finite number in [0, 1], got %s",
             show(ff, a));
    return problem;
  }
  if (c->profile_time_count == 0) {
    snprintf(problem, size, "profile_time_s: must have at least one point");
    return problem;
  }
  for (size_t i = 0; i < c->profile_time_count; ++i) {
    const double t = c->profile_time_s[i];
    if (!isfinite(t) || t < 0.0) {
      snprintf(problem, size, "profile_time_s: must be finite numbers >= 0, got %s at index %zu",
               show(t, a), i);
      return problem;
    }
    if (i > 0 && !(t > c->profile_time_s[i - 1])) {
      snprintf(problem, size,
               "profile_time_s: must be strictly increasing, got %s after %s at index %zu",
               show(t, a), show(c->profile_time_s[i - 1], b), i);
      return problem;
    }
  }
  if (c->profile_speed_count != c->profile_time_count) {
    snprintf(problem, size,
             "profile_speed_mps: must have one point per profile_time_s point (%zu), got %zu",
             c->profile_time_count, c->profile_speed_count);
    return problem;
  }
  for (size_t i = 0; i < c->profile_speed_count; ++i) {
    if (!isfinite(c->profile_speed_mps[i])) {
      snprintf(problem, size, "profile_speed_mps: must be finite numbers, got %s at index %zu",
               show(c->profile_speed_mps[i], a), i);
      return problem;
    }
  }
  if (!isfinite(c->initial_integral)) {
    snprintf(problem, size, "initial_integral: must be a finite number, got %s",
             show(c->initial_integral, a));
    return problem;
  }
  return NULL;
}

/* ------------------------------------------------------------------ parameters JSON */

static const char *const kKeys[] = {
    "proportional_gain", "integral_gain",         "duty_min",
    "duty_max",          "feedforward_duty",      "profile_time_s",
    "profile_speed_mps", "profile_interpolation", "initial_integral"};
enum { KEY_COUNT = sizeof kKeys / sizeof kKeys[0] };

static bool read_number(const cJSON *item, double *out, char *problem, size_t size) {
  if (!cJSON_IsNumber(item)) {
    snprintf(problem, size, "%s: must be a number", item->string);
    return false;
  }
  *out = item->valuedouble; /* cJSON parses with strtod: the exact double of the text */
  return true;
}

static bool read_numbers(const cJSON *item, double **out, size_t *count, char *problem,
                         size_t size) {
  if (!cJSON_IsArray(item)) {
    snprintf(problem, size, "%s: must be a list of numbers", item->string);
    return false;
  }
  const size_t n = (size_t)cJSON_GetArraySize(item);
  double *values = calloc(n ? n : 1, sizeof *values);
  if (!values) {
    snprintf(problem, size, "out of memory");
    return false;
  }
  size_t i = 0;
  for (const cJSON *e = item->child; e; e = e->next, ++i) {
    if (!cJSON_IsNumber(e)) {
      snprintf(problem, size, "%s: must be a list of numbers, got a non-number at index %zu",
               item->string, i);
      free(values);
      return false;
    }
    values[i] = e->valuedouble;
  }
  *out = values;
  *count = n;
  return true;
}

const char *pi_parse_parameters(const char *json, pi_config *out, char *problem, size_t size) {
  /* The kind's defaults (SpeedControllerConfig). */
  static double zero = 0.0;
  memset(out, 0, sizeof *out);
  out->duty_max = 1.0;
  out->profile_time_s = &zero;
  out->profile_time_count = 1;
  out->profile_speed_mps = &zero;
  out->profile_speed_count = 1;
  out->interpolation = PI_LINEAR;

  const char *end = NULL;
  cJSON *root = cJSON_ParseWithOpts(json, &end, 1);
  if (!root) {
    const size_t at = end && end >= json ? (size_t)(end - json) : 0;
    snprintf(problem, size, "not valid JSON (at character %zu of '%.200s')", at, json);
    return problem;
  }
  const char *result = NULL;
  if (!cJSON_IsObject(root)) {
    snprintf(problem, size, "must be a JSON object of parameters, got '%.200s'", json);
    result = problem;
  }
  bool seen[KEY_COUNT] = {false};
  for (const cJSON *item = result ? NULL : root->child; item && !result; item = item->next) {
    size_t k = 0;
    while (k < KEY_COUNT && strcmp(kKeys[k], item->string) != 0) ++k;
    if (k == KEY_COUNT) {
      snprintf(problem, size,
               "unknown parameter '%s' (a speed_controller takes proportional_gain, "
               "integral_gain, duty_min, duty_max, feedforward_duty, profile_time_s, "
               "profile_speed_mps, profile_interpolation, initial_integral)",
               item->string);
      result = problem;
      break;
    }
    if (seen[k]) {
      snprintf(problem, size, "%s: given twice", item->string);
      result = problem;
      break;
    }
    seen[k] = true;
    bool ok = true;
    switch (k) {
      case 0:
        ok = read_number(item, &out->proportional_gain, problem, size);
        break;
      case 1:
        ok = read_number(item, &out->integral_gain, problem, size);
        break;
      case 2:
        ok = read_number(item, &out->duty_min, problem, size);
        break;
      case 3:
        ok = read_number(item, &out->duty_max, problem, size);
        break;
      case 4:
        ok = read_number(item, &out->feedforward_duty, problem, size);
        break;
      case 5:
        ok = read_numbers(item, &out->profile_time_s, &out->profile_time_count, problem, size);
        break;
      case 6:
        ok = read_numbers(item, &out->profile_speed_mps, &out->profile_speed_count, problem, size);
        break;
      case 7:
        if (cJSON_IsString(item) && strcmp(item->valuestring, "linear") == 0) {
          out->interpolation = PI_LINEAR;
        } else if (cJSON_IsString(item) && strcmp(item->valuestring, "hold") == 0) {
          out->interpolation = PI_HOLD;
        } else {
          snprintf(problem, size, "profile_interpolation: must be linear or hold");
          ok = false;
        }
        break;
      default:
        ok = read_number(item, &out->initial_integral, problem, size);
        break;
    }
    if (!ok) result = problem;
  }
  cJSON_Delete(root);
  if (result) return result;
  return pi_validate(out, problem, size);
}
