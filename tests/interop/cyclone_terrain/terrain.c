/* cosim-cyclone-terrain: the terrain role of a cosim run, as an EXTERNAL participant in C
 * on Eclipse Cyclone DDS. It shares nothing with the project's runtime but the wire
 * contract (the IDL files in idl/, generated here by idlc) and follows the protocol of
 * the built-in hosts (common/src/host.cpp), implemented in ../common/cyclone_host.c:
 *
 *   status JOINING -> (terrain_state matched --readers readers, vehicle_kinematics matched
 *   a writer) READY -> START for --run-id -> for n = 0 .. floor(T/P): wait for every
 *   vehicle's kinematics of step floor(n*P/PV), write one terrain_state per vehicle ->
 *   FINISHED -> STOP (or ABORT) -> every sample acknowledged -> EXITED.
 *
 * The floor rule is that of services/terrain/terrain_model.cpp (see floor.c), so its
 * terrain_state samples are bit-identical to the built-in terrain's. */
#define _POSIX_C_SOURCE 200809L

#include <inttypes.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cyclone_host.h"
#include "dds/dds.h"
#include "floor.h"
#include "terrain_state.h"
#include "vehicle_state.h"

#define PROGRAM "cosim-cyclone-terrain"

/* ------------------------------------------------------------------ command line */

typedef struct terrain_options {
  int64_t vehicle_period_ns;
  floor_segment *segments;
  size_t segment_count;
} terrain_options;

enum { O_VPERIOD = 1, O_SEGMENT };

static void handle_option(int code, const char *value, void *context) {
  terrain_options *o = context;
  switch (code) {
    case O_VPERIOD:
      o->vehicle_period_ns = host_parse_int("vehicle-period-ns", value, 1, INT64_MAX);
      break;
    case O_SEGMENT: {
      floor_segment s;
      const char *problem = floor_parse_segment(value, &s);
      if (problem)
        host_usage_error("--segment '%s': %s (expected START_M:SLOPE_RAD:MU)", value, problem);
      if (o->segment_count == 0 && s.start_m != 0.0)
        host_usage_error("--segment '%s': the first segment must start at 0", value);
      if (o->segment_count > 0 && !(s.start_m > o->segments[o->segment_count - 1].start_m))
        host_usage_error("--segment '%s': segments must be given in increasing START_M", value);
      o->segments = host_realloc(o->segments, (o->segment_count + 1) * sizeof *o->segments);
      o->segments[o->segment_count++] = s;
      break;
    }
    default:
      break;
  }
}

static void parse_options(int argc, char **argv, host_options *common, terrain_options *o) {
  static const struct option own[] = {{"vehicle-period-ns", required_argument, NULL, O_VPERIOD},
                                      {"segment", required_argument, NULL, O_SEGMENT},
                                      {NULL, 0, NULL, 0}};
  memset(o, 0, sizeof *o);
  o->vehicle_period_ns = -1;
  const host_command_line command_line = {
      own, handle_option, o,
      "--domain D --run-id ID [--default-partition] --name NAME --period-ns P\n"
      "         --vehicle-period-ns PV --max-time-ns T --vehicles ev1[,ev2...]\n"
      "         [--readers K (2)] --segment START_M:SLOPE_RAD:MU [--segment ...]\n"
      "         [--join-timeout-ns N (30 s)] [--step-timeout-ns N (30 s)] [--verbose]\n"};
  host_parse_command_line(argc, argv, common, &command_line);
  if (o->vehicle_period_ns < 0) host_usage_error("--vehicle-period-ns is required");
  if (o->segment_count == 0)
    host_usage_error("--segment is required (at least one, starting at 0)");
}

/* ------------------------------------------------------------------ the participant */

typedef struct terrain {
  const host_options *opt;
  const terrain_options *own;
  host *host;
  dds_entity_t kinematics_reader, terrain_writer;
  host_held *positions; /* kinematics position_m, one per vehicle, in --vehicles order */
} terrain;

static void create_entities(terrain *t) {
  const dds_entity_t participant = host_participant(t->host);
  dds_entity_t kin_topic = dds_create_topic(participant, &cosim_VehicleKinematics_desc,
                                            "vehicle_kinematics", NULL, NULL);
  host_check(kin_topic, "create topic vehicle_kinematics");
  dds_entity_t terrain_topic =
      dds_create_topic(participant, &cosim_TerrainState_desc, "terrain_state", NULL, NULL);
  host_check(terrain_topic, "create topic terrain_state");
  t->kinematics_reader = host_step_reader(t->host, kin_topic, "vehicle_kinematics");
  t->terrain_writer = host_step_writer(t->host, terrain_topic, "terrain_state");
}

#define TAKE_BATCH 64

/* Takes every kinematics sample that arrived into the per-vehicle buffers; rejects what
 * the built-in host rejects (stamp not step x period, non-finite values, unknown id). */
static void drain_kinematics(void *context) {
  terrain *t = context;
  cosim_VehicleKinematics samples[TAKE_BATCH];
  void *ptrs[TAKE_BATCH];
  dds_sample_info_t infos[TAKE_BATCH];
  for (int i = 0; i < TAKE_BATCH; ++i) ptrs[i] = &samples[i];
  dds_return_t n;
  while ((n = dds_take(t->kinematics_reader, ptrs, infos, TAKE_BATCH, TAKE_BATCH)) > 0) {
    for (dds_return_t i = 0; i < n; ++i) {
      const cosim_VehicleKinematics *k = &samples[i];
      if (!infos[i].valid_data) continue; /* instance state change, no sample */
      if (!host_writer_admitted(t->host, t->kinematics_reader, infos[i].publication_handle))
        continue;
      const char *problem = NULL;
      if (k->sim_time_ns != (int64_t)k->step * t->own->vehicle_period_ns)
        problem = "stamp sim_time_ns is not step x period";
      else if (!isfinite(k->position_m) || !isfinite(k->velocity_mps) ||
               !isfinite(k->shaft_speed_radps))
        problem = "a value is not finite";
      const int v = problem ? -1 : host_vehicle_index(t->opt, k->vehicle_id);
      if (!problem && v < 0) problem = "unknown vehicle id";
      if (problem) {
        host_reject("vehicle_kinematics", k->vehicle_id, k->step, problem);
        continue;
      }
      host_held_store(&t->positions[v], k->step, k->position_m);
    }
  }
  host_check(n, "take vehicle_kinematics");
}

/* Runs terrain step n if every vehicle's input is there; else says what is missing. */
static bool try_step(void *context, int64_t n, host_wait *wait) {
  terrain *t = context;
  const host_options *o = t->opt;
  const int64_t time_ns = n * o->period_ns;
  const uint64_t held = (uint64_t)(time_ns / t->own->vehicle_period_ns);
  for (size_t v = 0; v < o->vehicle_count; ++v) {
    if (!host_held_find(&t->positions[v], held)) {
      snprintf(wait->text, sizeof wait->text, "vehicle_kinematics step %" PRIu64 " for %s", held,
               o->vehicles[v]);
      snprintf(wait->topic, sizeof wait->topic, "vehicle_kinematics");
      wait->step = (int64_t)held;
      return false;
    }
  }
  cosim_TerrainState out;
  memset(&out, 0, sizeof out);
  out.step = (uint64_t)n;
  out.sim_time_ns = time_ns;
  for (size_t v = 0; v < o->vehicle_count; ++v) {
    const double x = *host_held_find(&t->positions[v], held);
    const floor_segment *seg = floor_at(t->own->segments, t->own->segment_count, x);
    snprintf(out.vehicle_id, sizeof out.vehicle_id, "%s", o->vehicles[v]);
    out.slope_rad = seg->slope_rad;
    out.rolling_coefficient = seg->rolling_coefficient;
    host_check(dds_write(t->terrain_writer, &out), "write terrain_state");
  }
  const uint64_t keep_from = (uint64_t)((time_ns + o->period_ns) / t->own->vehicle_period_ns);
  for (size_t v = 0; v < o->vehicle_count; ++v)
    host_held_release_before(&t->positions[v], keep_from);
  return true;
}

int main(int argc, char **argv) {
  host_set_program(PROGRAM);
  host_options opt;
  terrain_options own;
  parse_options(argc, argv, &opt, &own);

  terrain t;
  memset(&t, 0, sizeof t);
  t.opt = &opt;
  t.own = &own;
  t.positions = calloc(opt.vehicle_count, sizeof *t.positions);
  t.host = host_create(&opt, "terrain");
  create_entities(&t);
  const host_stepper stepper = {&t, drain_kinematics, try_step};
  return host_run(t.host, &stepper);
}
