/* cosim-cyclone-speed-controller: a component of kind speed_controller (a discrete PI
 * controller from a measured speed to a PWM duty cycle), as an EXTERNAL participant in C
 * on Eclipse Cyclone DDS. It shares nothing with the project's runtime but the wire
 * contract (idl/signals.idl, idl/control.idl, generated here by idlc) and follows the
 * protocol of the built-in hosts (common/src/host.cpp), implemented in
 * ../common/cyclone_host.c:
 *
 *   status JOINING -> (NAME_state matched --readers readers, the input topic matched a
 *   writer) READY -> START for --run-id -> for n = 0 .. floor(T/P): wait for every
 *   vehicle's input sample of step floor(n*P/P_in), write one NAME_state per vehicle with
 *   the values duty, target_speed_mps, error_mps, integral -> FINISHED -> STOP (or ABORT)
 *   -> every sample acknowledged -> EXITED.
 *
 * Its parameters are the JSON object the launcher substitutes for {params_json}; the PI
 * law is that of services/speed_controller/speed_controller_model.cpp (see pi.c), so its
 * samples are bit-identical to those of the built-in component. */
#define _POSIX_C_SOURCE 200809L

#include <inttypes.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cyclone_host.h"
#include "dds/dds.h"
#include "pi.h"
#include "signals.h"

#define PROGRAM "cosim-cyclone-speed-controller"

enum { kOutputs = 4 }; /* duty, target_speed_mps, error_mps, integral */

/* ------------------------------------------------------------------ command line */

typedef struct controller_options {
  const char *input_topic;
  int input_field;  /* index of the measured speed in the input's values */
  int input_values; /* how many values an input sample carries; 0: not checked */
  int64_t input_period_ns;
  const char *output_topic; /* default NAME_state */
  const char *params_json;
  pi_config config;
} controller_options;

enum { O_INPUT_TOPIC = 1, O_INPUT_FIELD, O_INPUT_VALUES, O_INPUT_PERIOD, O_OUTPUT_TOPIC, O_PARAMS };

static void handle_option(int code, const char *value, void *context) {
  controller_options *o = context;
  switch (code) {
    case O_INPUT_TOPIC:
      if (*value == '\0' || strlen(value) > 200)
        host_usage_error("--input-topic: give 1 to 200 characters");
      o->input_topic = value;
      break;
    case O_INPUT_FIELD:
      o->input_field = (int)host_parse_int("input-field", value, 0, 63);
      break;
    case O_INPUT_VALUES:
      o->input_values = (int)host_parse_int("input-values", value, 1, 64);
      break;
    case O_INPUT_PERIOD:
      o->input_period_ns = host_parse_int("input-period-ns", value, 1, INT64_MAX);
      break;
    case O_OUTPUT_TOPIC:
      if (*value == '\0' || strlen(value) > 200)
        host_usage_error("--output-topic: give 1 to 200 characters");
      o->output_topic = value;
      break;
    case O_PARAMS:
      o->params_json = value;
      break;
    default:
      break;
  }
}

static void parse_options(int argc, char **argv, host_options *common, controller_options *o) {
  static const struct option own[] = {{"input-topic", required_argument, NULL, O_INPUT_TOPIC},
                                      {"input-field", required_argument, NULL, O_INPUT_FIELD},
                                      {"input-values", required_argument, NULL, O_INPUT_VALUES},
                                      {"input-period-ns", required_argument, NULL, O_INPUT_PERIOD},
                                      {"output-topic", required_argument, NULL, O_OUTPUT_TOPIC},
                                      {"params-json", required_argument, NULL, O_PARAMS},
                                      {NULL, 0, NULL, 0}};
  memset(o, 0, sizeof *o);
  o->input_field = -1;
  o->input_period_ns = -1;
  const host_command_line command_line = {
      own, handle_option, o,
      "--domain D --run-id ID [--default-partition] --name NAME --period-ns P\n"
      "         --max-time-ns T --vehicles ev1[,ev2...] [--readers K (2)]\n"
      "         --input-topic TOPIC --input-field I --input-period-ns P_IN\n"
      "         [--input-values N] [--output-topic TOPIC (NAME_state)]\n"
      "         --params-json '{\"proportional_gain\":1.0,...}'\n"
      "         [--join-timeout-ns N (30 s)] [--step-timeout-ns N (30 s)] [--verbose]\n"};
  host_parse_command_line(argc, argv, common, &command_line);
  if (!o->input_topic) host_usage_error("--input-topic is required");
  if (o->input_field < 0) host_usage_error("--input-field is required");
  if (o->input_values > 0 && o->input_field >= o->input_values)
    host_usage_error("--input-field: %d is not an index of the %d values of %s", o->input_field,
                     o->input_values, o->input_topic);
  if (o->input_period_ns < 0) host_usage_error("--input-period-ns is required");
  if (!o->params_json) host_usage_error("--params-json is required");
  char problem[512];
  if (pi_parse_parameters(o->params_json, &o->config, problem, sizeof problem))
    host_usage_error("--params-json: %s", problem);
  if (!o->output_topic) {
    static char topic[80];
    snprintf(topic, sizeof topic, "%s_state", common->name);
    o->output_topic = topic;
  }
}

/* ------------------------------------------------------------------ the participant */

typedef struct controller {
  const host_options *opt;
  const controller_options *own;
  host *host;
  dds_entity_t input_reader, output_writer;
  host_held *measured; /* the input field, one per vehicle, in --vehicles order */
  double *integral;    /* I_k, one per vehicle */
  double step_s;       /* the period in seconds, as the built-in component computes it */
} controller;

static void create_entities(controller *c) {
  const dds_entity_t participant = host_participant(c->host);
  char what[256];
  dds_entity_t input =
      dds_create_topic(participant, &cosim_SignalSample_desc, c->own->input_topic, NULL, NULL);
  snprintf(what, sizeof what, "create topic %s", c->own->input_topic);
  host_check(input, what);
  dds_entity_t output =
      dds_create_topic(participant, &cosim_SignalSample_desc, c->own->output_topic, NULL, NULL);
  snprintf(what, sizeof what, "create topic %s", c->own->output_topic);
  host_check(output, what);
  c->input_reader = host_step_reader(c->host, input, c->own->input_topic);
  c->output_writer = host_step_writer(c->host, output, c->own->output_topic);
}

#define TAKE_BATCH 64

/* Why an input sample is refused (what the built-in host refuses: a stamp that is not
 * step x period, a value that is not finite, another number of values, an unknown
 * vehicle), or NULL. */
static const char *check_input(const controller *c, const cosim_SignalSample *s, int *vehicle,
                               char *buf, size_t size) {
  const int64_t period = c->own->input_period_ns;
  int64_t stamp = 0;
  if (s->step > (uint64_t)INT64_MAX || __builtin_mul_overflow((int64_t)s->step, period, &stamp)) {
    snprintf(buf, size, "step %" PRIu64 " is out of range", s->step);
    return buf;
  }
  if (s->sim_time_ns != stamp) {
    snprintf(buf, size, "stamp sim_time_ns %" PRId64 " is not step %" PRIu64 " x period %" PRId64,
             s->sim_time_ns, s->step, period);
    return buf;
  }
  for (uint32_t i = 0; i < s->values._length; ++i) {
    if (!isfinite(s->values._buffer[i])) {
      snprintf(buf, size, "value is not finite");
      return buf;
    }
  }
  if (c->own->input_values > 0 && s->values._length != (uint32_t)c->own->input_values) {
    snprintf(buf, size, "carries %" PRIu32 " values, expected %d", s->values._length,
             c->own->input_values);
    return buf;
  }
  if (s->values._length <= (uint32_t)c->own->input_field) {
    snprintf(buf, size, "carries %" PRIu32 " values, none at index %d", s->values._length,
             c->own->input_field);
    return buf;
  }
  *vehicle = host_vehicle_index(c->opt, s->vehicle_id);
  if (*vehicle < 0) {
    snprintf(buf, size, "unknown vehicle id '%s'", s->vehicle_id);
    return buf;
  }
  return NULL;
}

/* Takes every input sample that arrived into the per-vehicle buffers (on loan: the
 * values are a sequence). */
static void drain_input(void *context) {
  controller *c = context;
  void *ptrs[TAKE_BATCH];
  dds_sample_info_t infos[TAKE_BATCH];
  dds_return_t n;
  for (;;) {
    memset(ptrs, 0, sizeof ptrs);
    n = dds_take(c->input_reader, ptrs, infos, TAKE_BATCH, TAKE_BATCH);
    if (n <= 0) break;
    for (dds_return_t i = 0; i < n; ++i) {
      const cosim_SignalSample *s = ptrs[i];
      if (!infos[i].valid_data) continue; /* instance state change, no sample */
      if (!host_writer_admitted(c->host, c->input_reader, infos[i].publication_handle)) continue;
      char why[160];
      int v = -1;
      const char *problem = check_input(c, s, &v, why, sizeof why);
      if (problem) {
        host_reject(c->own->input_topic, s->vehicle_id, s->step, problem);
        continue;
      }
      host_held_store(&c->measured[v], s->step, s->values._buffer[c->own->input_field]);
    }
    host_check(dds_return_loan(c->input_reader, ptrs, n), "return loan");
  }
  host_check(n, "take input");
}

/* Runs controller step n if every vehicle's measured speed is there; else says what is
 * missing. */
static bool try_step(void *context, int64_t n, host_wait *wait) {
  controller *c = context;
  const host_options *o = c->opt;
  const int64_t time_ns = n * o->period_ns;
  const uint64_t held = (uint64_t)(time_ns / c->own->input_period_ns); /* zero-order hold */
  for (size_t v = 0; v < o->vehicle_count; ++v) {
    if (!host_held_find(&c->measured[v], held)) {
      snprintf(wait->text, sizeof wait->text, "%s step %" PRIu64 " for %s", c->own->input_topic,
               held, o->vehicles[v]);
      snprintf(wait->topic, sizeof wait->topic, "%s", c->own->input_topic);
      wait->step = (int64_t)held;
      return false;
    }
  }
  /* to_seconds() of common/include/cosim/sim_time.hpp */
  const double time_s = (double)time_ns / 1e9;
  double values[kOutputs];
  cosim_SignalSample out;
  memset(&out, 0, sizeof out);
  out.step = (uint64_t)n;
  out.sim_time_ns = time_ns;
  out.values._buffer = values;
  out.values._length = out.values._maximum = kOutputs;
  out.values._release = false;
  for (size_t v = 0; v < o->vehicle_count; ++v) {
    const double measured = *host_held_find(&c->measured[v], held);
    const pi_outputs r = pi_step(&c->own->config, &c->integral[v], measured, time_s, c->step_s);
    values[0] = r.duty;
    values[1] = r.target_speed_mps;
    values[2] = r.error_mps;
    values[3] = r.integral;
    snprintf(out.vehicle_id, sizeof out.vehicle_id, "%s", o->vehicles[v]);
    host_check(dds_write(c->output_writer, &out), "write output");
  }
  const uint64_t keep_from = (uint64_t)((time_ns + o->period_ns) / c->own->input_period_ns);
  for (size_t v = 0; v < o->vehicle_count; ++v)
    host_held_release_before(&c->measured[v], keep_from);
  return true;
}

int main(int argc, char **argv) {
  host_set_program(PROGRAM);
  host_options opt;
  controller_options own;
  parse_options(argc, argv, &opt, &own);

  controller c;
  memset(&c, 0, sizeof c);
  c.opt = &opt;
  c.own = &own;
  c.measured = host_realloc(NULL, opt.vehicle_count * sizeof *c.measured);
  memset(c.measured, 0, opt.vehicle_count * sizeof *c.measured);
  c.integral = host_realloc(NULL, opt.vehicle_count * sizeof *c.integral);
  for (size_t v = 0; v < opt.vehicle_count; ++v) c.integral[v] = own.config.initial_integral;
  c.step_s = (double)opt.period_ns / 1e9;
  c.host = host_create(&opt, "speed_controller");
  if (opt.verbose)
    fprintf(stderr, PROGRAM ": %s reads %s value %d every %" PRId64 " ns, writes %s\n", opt.name,
            own.input_topic, own.input_field, own.input_period_ns, own.output_topic);
  create_entities(&c);
  const host_stepper stepper = {&c, drain_input, try_step};
  return host_run(c.host, &stepper);
}
