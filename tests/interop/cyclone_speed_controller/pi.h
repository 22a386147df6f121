/* The speed_controller kind's model: a discrete PI controller from a measured speed to a
 * PWM duty cycle, following a target-speed profile. The same law, with the same
 * floating-point operations in the same order, as services/speed_controller/
 * speed_controller_model.cpp, so its outputs are bit-identical to the built-in ones:
 *
 *   e_k    = v_target(t_k) - v_measured,k
 *   u_k    = Kp e_k + I_k + d_ff
 *   duty_k = clamp(u_k, duty_min, duty_max)
 *   I_k+1  = I_k + Ki dt e_k, skipped when (u_k >= duty_max and e_k > 0)
 *                                       or (u_k <= duty_min and e_k < 0)
 *
 * v_target is linear between profile points (`hold`: v_i from t_i up to t_i+1), the first
 * speed before the first point and the last after the last. */
#ifndef COSIM_CYCLONE_PI_H
#define COSIM_CYCLONE_PI_H

#include <stddef.h>

typedef enum pi_interpolation { PI_LINEAR, PI_HOLD } pi_interpolation;

typedef struct pi_config {
  double proportional_gain;  /* Kp >= 0 */
  double integral_gain;      /* Ki >= 0 */
  double duty_min, duty_max; /* 0 <= duty_min < duty_max <= 1 */
  double feedforward_duty;   /* d_ff in [0, 1] */
  double *profile_time_s;    /* t_i >= 0, strictly increasing, at least one */
  size_t profile_time_count;
  double *profile_speed_mps; /* v_i finite, one per t_i */
  size_t profile_speed_count;
  pi_interpolation interpolation;
  double initial_integral; /* I_0, finite */
} pi_config;

typedef struct pi_outputs {
  double duty;             /* duty_k, in [duty_min, duty_max] */
  double target_speed_mps; /* v_target(t_k) */
  double error_mps;        /* e_k */
  double integral;         /* I_k, the integrator used at this step */
} pi_outputs;

/* The kind's parameters from the JSON object the launcher substitutes for {params_json}
 * (every key as the model uses it, defaults included; a missing key takes the kind's
 * default). NULL when usable, else the problem (in `problem`), as "KEY: problem" for a bad
 * value (the built-in kind's text), or what is wrong with the JSON. */
const char *pi_parse_parameters(const char *json, pi_config *out, char *problem, size_t size);

/* NULL when the configuration is usable, else "KEY: problem" for the first bad key. */
const char *pi_validate(const pi_config *c, char *problem, size_t size);

/* v_target(time_s). */
double pi_target_speed(const pi_config *c, double time_s);

/* The PI law at time_s (= t_k) for the measured speed; then *integral: I_k -> I_k+1 over
 * step_s. */
pi_outputs pi_step(const pi_config *c, double *integral, double measured_speed_mps, double time_s,
                   double step_s);

#endif
