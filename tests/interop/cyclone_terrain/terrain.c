/* cosim-cyclone-terrain: the terrain role of a cosim run, as an EXTERNAL participant in C
 * on Eclipse Cyclone DDS. It shares nothing with the project's runtime but the wire
 * contract (the IDL files in idl/, generated here by idlc) and follows the protocol of
 * the built-in hosts (common/src/host.cpp):
 *
 *   status JOINING -> (terrain_state matched --readers readers, vehicle_kinematics matched
 *   a writer) READY -> START for --run-id -> for n = 0 .. floor(T/P): wait for every
 *   vehicle's kinematics of step floor(n*P/PV), write one terrain_state per vehicle ->
 *   FINISHED -> STOP (or ABORT) -> every sample acknowledged -> EXITED.
 *
 * The floor rule is that of services/terrain/terrain_model.cpp (see floor.c), so its
 * terrain_state samples are bit-identical to the built-in terrain's. */
#define _POSIX_C_SOURCE 200809L

#include <getopt.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "control.h"
#include "dds/dds.h"
#include "floor.h"
#include "terrain_state.h"
#include "vehicle_state.h"

#define PROGRAM "cosim-cyclone-terrain"

enum {
  EXIT_OK = 0,
  EXIT_FAILED = 1,
  EXIT_USAGE = 2,
  EXIT_TIMEOUT = 3,
  EXIT_ABORTED = 4,
  EXIT_REFUSED = 5,
  EXIT_INTERRUPTED = 130
};
/* cosim::ParticipantState and cosim::RunCommand (common/include/cosim/topics.hpp) */
enum {
  ST_JOINING = 0,
  ST_READY = 1,
  ST_RUNNING = 2,
  ST_FINISHED = 3,
  ST_FAILED = 6,
  ST_EXITED = 7
};
enum { CMD_START = 1, CMD_STOP = 2, CMD_ABORT = 3 };

static const dds_duration_t kWaitSlice = DDS_MSECS(50);
static const dds_duration_t kProgressInterval = DDS_MSECS(250);
static const dds_duration_t kAckTimeout = DDS_SECS(5);
static const dds_duration_t kMaxBlocking = DDS_SECS(30);

/* ------------------------------------------------------------------ command line */

typedef struct options {
  int domain;
  const char *run_id;
  const char *name;
  int64_t period_ns;
  int64_t vehicle_period_ns;
  int64_t max_time_ns;
  char **vehicles;
  size_t vehicle_count;
  int readers;
  floor_segment *segments;
  size_t segment_count;
  int64_t join_timeout_ns; /* no START (or no peers) within this: exit 3 */
  int64_t step_timeout_ns; /* a step's input missing for this long: exit 3 */
  bool verbose;
} options;

static _Noreturn void usage_error(const char *format, ...) {
  va_list args;
  va_start(args, format);
  fputs(PROGRAM ": ", stderr);
  vfprintf(stderr, format, args);
  fputc('\n', stderr);
  va_end(args);
  exit(EXIT_USAGE);
}

static int64_t parse_int(const char *option, const char *text, int64_t min, int64_t max) {
  char *end = NULL;
  long long value = strtoll(text, &end, 10);
  if (end == text || *end != '\0') usage_error("--%s: '%s' is not an integer", option, text);
  if (value < min || value > max)
    usage_error("--%s: %lld is out of range [%" PRId64 ", %" PRId64 "]", option, value, min, max);
  return (int64_t)value;
}

static void parse_vehicles(const char *text, options *o) {
  char *copy = strdup(text);
  size_t cap = 1;
  for (const char *p = text; *p; ++p) cap += *p == ',';
  o->vehicles = calloc(cap, sizeof *o->vehicles);
  o->vehicle_count = 0;
  /* strtok would skip empty items ("ev1,,ev2"): split by hand */
  char *item = copy;
  for (size_t i = 0; i < cap; ++i) {
    char *comma = strchr(item, ',');
    if (comma) *comma = '\0';
    if (*item == '\0') usage_error("--vehicles: empty vehicle id in '%s'", text);
    if (strlen(item) > 32) usage_error("--vehicles: '%s' is longer than 32 characters", item);
    for (size_t j = 0; j < o->vehicle_count; ++j)
      if (strcmp(o->vehicles[j], item) == 0) usage_error("--vehicles: '%s' given twice", item);
    o->vehicles[o->vehicle_count++] = item;
    item = comma ? comma + 1 : NULL;
  }
}

static void parse_options(int argc, char **argv, options *o) {
  enum {
    O_DOMAIN = 1,
    O_RUN_ID,
    O_NAME,
    O_PERIOD,
    O_VPERIOD,
    O_MAXTIME,
    O_VEHICLES,
    O_READERS,
    O_SEGMENT,
    O_JOIN_TIMEOUT,
    O_STEP_TIMEOUT,
    O_VERBOSE,
    O_HELP
  };
  static const struct option longopts[] = {
      {"domain", required_argument, NULL, O_DOMAIN},
      {"run-id", required_argument, NULL, O_RUN_ID},
      {"name", required_argument, NULL, O_NAME},
      {"period-ns", required_argument, NULL, O_PERIOD},
      {"vehicle-period-ns", required_argument, NULL, O_VPERIOD},
      {"max-time-ns", required_argument, NULL, O_MAXTIME},
      {"vehicles", required_argument, NULL, O_VEHICLES},
      {"readers", required_argument, NULL, O_READERS},
      {"segment", required_argument, NULL, O_SEGMENT},
      {"join-timeout-ns", required_argument, NULL, O_JOIN_TIMEOUT},
      {"step-timeout-ns", required_argument, NULL, O_STEP_TIMEOUT},
      {"verbose", no_argument, NULL, O_VERBOSE},
      {"help", no_argument, NULL, O_HELP},
      {NULL, 0, NULL, 0}};
  memset(o, 0, sizeof *o);
  o->domain = 0;
  o->readers = 2;
  o->period_ns = o->vehicle_period_ns = o->max_time_ns = -1;
  o->join_timeout_ns = o->step_timeout_ns = DDS_SECS(30);
  o->segments = calloc((size_t)argc, sizeof *o->segments); /* at most one per argument */
  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, ":", longopts, NULL)) != -1) {
    switch (c) {
      case O_DOMAIN:
        o->domain = (int)parse_int("domain", optarg, 0, 232);
        break;
      case O_RUN_ID:
        if (*optarg == '\0' || strlen(optarg) > 64)
          usage_error("--run-id: give 1 to 64 characters");
        o->run_id = optarg;
        break;
      case O_NAME:
        if (*optarg == '\0' || strlen(optarg) > 64) usage_error("--name: give 1 to 64 characters");
        o->name = optarg;
        break;
      case O_PERIOD:
        o->period_ns = parse_int("period-ns", optarg, 1, INT64_MAX);
        break;
      case O_VPERIOD:
        o->vehicle_period_ns = parse_int("vehicle-period-ns", optarg, 1, INT64_MAX);
        break;
      case O_MAXTIME:
        o->max_time_ns = parse_int("max-time-ns", optarg, 0, INT64_MAX);
        break;
      case O_VEHICLES:
        parse_vehicles(optarg, o);
        break;
      case O_READERS:
        o->readers = (int)parse_int("readers", optarg, 0, 1000);
        break;
      case O_SEGMENT: {
        floor_segment s;
        const char *problem = floor_parse_segment(optarg, &s);
        if (problem)
          usage_error("--segment '%s': %s (expected START_M:SLOPE_RAD:MU)", optarg, problem);
        if (o->segment_count == 0 && s.start_m != 0.0)
          usage_error("--segment '%s': the first segment must start at 0", optarg);
        if (o->segment_count > 0 && !(s.start_m > o->segments[o->segment_count - 1].start_m))
          usage_error("--segment '%s': segments must be given in increasing START_M", optarg);
        o->segments[o->segment_count++] = s;
        break;
      }
      case O_JOIN_TIMEOUT:
        o->join_timeout_ns = parse_int("join-timeout-ns", optarg, 1, INT64_MAX / 2);
        break;
      case O_STEP_TIMEOUT:
        o->step_timeout_ns = parse_int("step-timeout-ns", optarg, 1, INT64_MAX / 2);
        break;
      case O_VERBOSE:
        o->verbose = true;
        break;
      case O_HELP:
        printf("usage: " PROGRAM
               " --domain D --run-id ID --name NAME --period-ns P\n"
               "         --vehicle-period-ns PV --max-time-ns T --vehicles ev1[,ev2...]\n"
               "         [--readers K (2)] --segment START_M:SLOPE_RAD:MU [--segment ...]\n"
               "         [--join-timeout-ns N (30 s)] [--step-timeout-ns N (30 s)] [--verbose]\n");
        exit(EXIT_OK);
      case ':':
        usage_error("%s needs a value", argv[optind - 1]);
      default:
        usage_error("unknown option '%s'", argv[optind - 1]);
    }
  }
  if (optind < argc) usage_error("unexpected argument '%s'", argv[optind]);
  if (!o->run_id) usage_error("--run-id is required");
  if (!o->name) usage_error("--name is required");
  if (o->period_ns < 0) usage_error("--period-ns is required");
  if (o->vehicle_period_ns < 0) usage_error("--vehicle-period-ns is required");
  if (o->max_time_ns < 0) usage_error("--max-time-ns is required");
  if (o->vehicle_count == 0) usage_error("--vehicles is required");
  if (o->segment_count == 0) usage_error("--segment is required (at least one, starting at 0)");
}

/* ------------------------------------------------------------------ time, signals */

static volatile sig_atomic_t interrupted = 0;
static void on_signal(int signo) {
  (void)signo;
  interrupted = 1;
}

static dds_time_t now_mono(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (dds_time_t)ts.tv_sec * DDS_NSECS_IN_SEC + ts.tv_nsec;
}

/* ------------------------------------------------------------------ kinematics buffer */

/* Positions of one vehicle by kinematics step, until the terrain step that needs them ran.
 * take() hands samples over grouped by instance, not in write order: order comes only
 * from the step stamp. */
typedef struct kin_entry {
  uint64_t step;
  double position_m;
} kin_entry;

typedef struct kin_buffer {
  kin_entry *entries;
  size_t count, capacity;
} kin_buffer;

static void kin_store(kin_buffer *b, uint64_t step, double position_m) {
  for (size_t i = 0; i < b->count; ++i) {
    if (b->entries[i].step == step) { /* a repeat replaces, as InputPort::deliver does */
      b->entries[i].position_m = position_m;
      return;
    }
  }
  if (b->count == b->capacity) {
    b->capacity = b->capacity ? 2 * b->capacity : 16;
    b->entries = realloc(b->entries, b->capacity * sizeof *b->entries);
    if (!b->entries) {
      fputs(PROGRAM ": out of memory\n", stderr);
      exit(EXIT_FAILED);
    }
  }
  b->entries[b->count++] = (kin_entry){step, position_m};
}

static const kin_entry *kin_find(const kin_buffer *b, uint64_t step) {
  for (size_t i = 0; i < b->count; ++i)
    if (b->entries[i].step == step) return &b->entries[i];
  return NULL;
}

static void kin_release_before(kin_buffer *b, uint64_t keep_from) {
  size_t kept = 0;
  for (size_t i = 0; i < b->count; ++i)
    if (b->entries[i].step >= keep_from) b->entries[kept++] = b->entries[i];
  b->count = kept;
}

/* ------------------------------------------------------------------ the participant */

typedef struct terrain {
  const options *opt;
  dds_entity_t participant, waitset;
  dds_entity_t kinematics_reader, kinematics_condition;
  dds_entity_t control_reader, control_condition;
  dds_entity_t terrain_writer, status_writer;
  kin_buffer *kinematics; /* one per vehicle, in --vehicles order */
  bool started, stop, abort;
  int64_t final_time_ns;
  char abort_reason[257];
  /* START names the admitted participants (24-hex-digit GUID prefixes, comma-separated;
   * empty: everyone). Samples from any other participant are ignored. */
  char admitted[sizeof((cosim_RunControl *)0)->admitted];
  char own_prefix[25];
  struct writer_verdict {
    dds_instance_handle_t handle;
    bool admitted;
  } * verdicts;
  size_t verdict_count;
} terrain;

static void dds_check(dds_return_t rc, const char *what) {
  if (rc < 0) {
    fprintf(stderr, PROGRAM ": %s: %s\n", what, dds_strretcode(rc));
    exit(EXIT_FAILED);
  }
}

static dds_qos_t *step_qos(void) {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, kMaxBlocking);
  dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
  dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
  return q;
}

/* Control topics: writers KEEP_LAST 1, readers KEEP_LAST 32 (as configs/qos/cosim.xml). */
static dds_qos_t *control_qos(int32_t depth) {
  dds_qos_t *q = dds_create_qos();
  dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, kMaxBlocking);
  dds_qset_history(q, DDS_HISTORY_KEEP_LAST, depth);
  dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
  return q;
}

static void guid_prefix_hex(const dds_guid_t *guid, char out[25]) {
  static const char digits[] = "0123456789abcdef";
  for (int i = 0; i < 12; ++i) {
    out[2 * i] = digits[guid->v[i] >> 4];
    out[2 * i + 1] = digits[guid->v[i] & 0xf];
  }
  out[24] = '\0';
}

/* waiting_topic / waiting_step: the input a running participant waits for ("" / -1 when
 * none). */
static void publish_status(terrain *t, int32_t state, int64_t last_step, int64_t last_time_ns,
                           const char *message, const char *waiting_topic, int64_t waiting_step) {
  cosim_ParticipantStatus s;
  memset(&s, 0, sizeof s);
  snprintf(s.run_id, sizeof s.run_id, "%s", t->opt->run_id);
  snprintf(s.name, sizeof s.name, "%s", t->opt->name);
  snprintf(s.role, sizeof s.role, "%s", "terrain");
  s.state = state;
  s.period_ns = t->opt->period_ns;
  s.last_step = last_step;
  s.last_sim_time_ns = last_time_ns;
  snprintf(s.message, sizeof s.message, "%s", message ? message : "");
  snprintf(s.waiting_topic, sizeof s.waiting_topic, "%s", waiting_topic);
  s.waiting_step = waiting_step;
  dds_check(dds_write(t->status_writer, &s), "write participant_status");
}

static void create_entities(terrain *t) {
  const options *o = t->opt;
  dds_qos_t *pqos = dds_create_qos();
  dds_qset_entity_name(pqos, o->name); /* what discovery tools show */
  t->participant = dds_create_participant((dds_domainid_t)o->domain, pqos, NULL);
  dds_delete_qos(pqos);
  dds_check(t->participant, "create participant");
  dds_guid_t guid;
  dds_check(dds_get_guid(t->participant, &guid), "participant GUID");
  guid_prefix_hex(&guid, t->own_prefix);
  dds_entity_t kin_topic = dds_create_topic(t->participant, &cosim_VehicleKinematics_desc,
                                            "vehicle_kinematics", NULL, NULL);
  dds_check(kin_topic, "create topic vehicle_kinematics");
  dds_entity_t terrain_topic =
      dds_create_topic(t->participant, &cosim_TerrainState_desc, "terrain_state", NULL, NULL);
  dds_check(terrain_topic, "create topic terrain_state");
  dds_entity_t status_topic = dds_create_topic(t->participant, &cosim_ParticipantStatus_desc,
                                               "participant_status", NULL, NULL);
  dds_check(status_topic, "create topic participant_status");
  dds_entity_t control_topic =
      dds_create_topic(t->participant, &cosim_RunControl_desc, "run_control", NULL, NULL);
  dds_check(control_topic, "create topic run_control");

  dds_qos_t *step = step_qos(), *control_w = control_qos(1), *control_r = control_qos(32);
  t->kinematics_reader = dds_create_reader(t->participant, kin_topic, step, NULL);
  dds_check(t->kinematics_reader, "create reader vehicle_kinematics");
  t->terrain_writer = dds_create_writer(t->participant, terrain_topic, step, NULL);
  dds_check(t->terrain_writer, "create writer terrain_state");
  /* Leaving unregisters our status instance but does not dispose it: the key is the name,
   * which a refused second claimant shares with the admitted one. */
  dds_qset_writer_data_lifecycle(control_w, false);
  t->status_writer = dds_create_writer(t->participant, status_topic, control_w, NULL);
  dds_check(t->status_writer, "create writer participant_status");
  t->control_reader = dds_create_reader(t->participant, control_topic, control_r, NULL);
  dds_check(t->control_reader, "create reader run_control");
  dds_delete_qos(step);
  dds_delete_qos(control_w);
  dds_delete_qos(control_r);

  /* One wait set: data on either reader, and (while joining) the match statuses. */
  t->waitset = dds_create_waitset(t->participant);
  dds_check(t->waitset, "create waitset");
  t->kinematics_condition = dds_create_readcondition(t->kinematics_reader, DDS_ANY_STATE);
  t->control_condition = dds_create_readcondition(t->control_reader, DDS_ANY_STATE);
  dds_check(t->kinematics_condition, "create read condition");
  dds_check(t->control_condition, "create read condition");
  dds_check(dds_waitset_attach(t->waitset, t->kinematics_condition, 0), "attach");
  dds_check(dds_waitset_attach(t->waitset, t->control_condition, 0), "attach");
  dds_check(dds_set_status_mask(t->terrain_writer, DDS_PUBLICATION_MATCHED_STATUS), "mask");
  dds_check(dds_set_status_mask(t->kinematics_reader, DDS_SUBSCRIPTION_MATCHED_STATUS), "mask");
  dds_check(dds_waitset_attach(t->waitset, t->terrain_writer, 0), "attach");
  dds_check(dds_waitset_attach(t->waitset, t->kinematics_reader, 0), "attach");
}

/* "" when matched as the topology expects, else what is missing (into buf). */
static const char *unmatched(terrain *t, char *buf, size_t size) {
  dds_publication_matched_status_t pub;
  dds_subscription_matched_status_t sub;
  dds_check(dds_get_publication_matched_status(t->terrain_writer, &pub), "matched status");
  dds_check(dds_get_subscription_matched_status(t->kinematics_reader, &sub), "matched status");
  if ((int)pub.current_count < t->opt->readers) {
    snprintf(buf, size, "terrain_state has %" PRIu32 " of %d readers", pub.current_count,
             t->opt->readers);
    return buf;
  }
  if (sub.current_count < 1) {
    snprintf(buf, size, "vehicle_kinematics has no writer");
    return buf;
  }
  return "";
}

#define TAKE_BATCH 64

static void poll_control(terrain *t) {
  cosim_RunControl samples[TAKE_BATCH];
  void *ptrs[TAKE_BATCH];
  dds_sample_info_t infos[TAKE_BATCH];
  for (int i = 0; i < TAKE_BATCH; ++i) ptrs[i] = &samples[i];
  dds_return_t n;
  while ((n = dds_take(t->control_reader, ptrs, infos, TAKE_BATCH, TAKE_BATCH)) > 0) {
    for (dds_return_t i = 0; i < n; ++i) {
      const cosim_RunControl *c = &samples[i];
      if (!infos[i].valid_data || strcmp(c->run_id, t->opt->run_id) != 0) continue;
      switch (c->command) {
        case CMD_START:
          t->started = true;
          snprintf(t->admitted, sizeof t->admitted, "%s", c->admitted);
          break;
        case CMD_STOP:
          t->stop = true;
          t->final_time_ns = c->final_time_ns;
          break;
        case CMD_ABORT:
          t->abort = true;
          snprintf(t->abort_reason, sizeof t->abort_reason, "%s", c->reason);
          break;
        default:
          break;
      }
    }
  }
  dds_check(n, "take run_control");
}

static int vehicle_index(const terrain *t, const char *id) {
  for (size_t i = 0; i < t->opt->vehicle_count; ++i)
    if (strcmp(t->opt->vehicles[i], id) == 0) return (int)i;
  return -1;
}

static bool in_admitted(const char *list, const char *prefix) {
  if (list[0] == '\0') return true; /* no list: everyone (as the built-in hosts) */
  const size_t n = strlen(prefix);
  for (const char *at = list; *at;) {
    const char *comma = strchr(at, ',');
    const size_t len = comma ? (size_t)(comma - at) : strlen(at);
    if (len == n && strncmp(at, prefix, n) == 0) return true;
    if (!comma) break;
    at = comma + 1;
  }
  return false;
}

/* Whether the writer of a kinematics sample belongs to an admitted participant (decided
 * once per writer, from its GUID as discovered). */
static bool writer_admitted(terrain *t, dds_instance_handle_t publication) {
  for (size_t i = 0; i < t->verdict_count; ++i)
    if (t->verdicts[i].handle == publication) return t->verdicts[i].admitted;
  char prefix[25] = "(unknown)";
  bool ok = t->admitted[0] == '\0';
  dds_builtintopic_endpoint_t *w =
      dds_get_matched_publication_data(t->kinematics_reader, publication);
  if (w) {
    guid_prefix_hex(&w->key, prefix);
    ok = in_admitted(t->admitted, prefix);
    dds_builtintopic_free_endpoint(w);
  }
  if (!ok)
    fprintf(stderr,
            PROGRAM
            ": rejected samples on vehicle_kinematics from participant %s: "
            "not an admitted participant\n",
            prefix);
  t->verdicts = realloc(t->verdicts, (t->verdict_count + 1) * sizeof *t->verdicts);
  if (!t->verdicts) {
    fputs(PROGRAM ": out of memory\n", stderr);
    exit(EXIT_FAILED);
  }
  t->verdicts[t->verdict_count++] = (struct writer_verdict){publication, ok};
  return ok;
}

/* Takes every kinematics sample that arrived into the per-vehicle buffers; rejects what
 * the built-in host rejects (stamp not step x period, non-finite values, unknown id). */
static void drain_kinematics(terrain *t) {
  cosim_VehicleKinematics samples[TAKE_BATCH];
  void *ptrs[TAKE_BATCH];
  dds_sample_info_t infos[TAKE_BATCH];
  for (int i = 0; i < TAKE_BATCH; ++i) ptrs[i] = &samples[i];
  dds_return_t n;
  while ((n = dds_take(t->kinematics_reader, ptrs, infos, TAKE_BATCH, TAKE_BATCH)) > 0) {
    for (dds_return_t i = 0; i < n; ++i) {
      const cosim_VehicleKinematics *k = &samples[i];
      if (!infos[i].valid_data) continue; /* instance state change, no sample */
      if (!writer_admitted(t, infos[i].publication_handle)) continue;
      const char *problem = NULL;
      if (k->sim_time_ns != (int64_t)k->step * t->opt->vehicle_period_ns)
        problem = "stamp sim_time_ns is not step x period";
      else if (!isfinite(k->position_m) || !isfinite(k->velocity_mps) ||
               !isfinite(k->shaft_speed_radps))
        problem = "a value is not finite";
      const int v = problem ? -1 : vehicle_index(t, k->vehicle_id);
      if (!problem && v < 0) problem = "unknown vehicle id";
      if (problem) {
        fprintf(stderr,
                PROGRAM ": rejected sample on vehicle_kinematics (vehicle '%s', step %" PRIu64
                        "): %s\n",
                k->vehicle_id, k->step, problem);
        continue;
      }
      kin_store(&t->kinematics[v], k->step, k->position_m);
    }
  }
  dds_check(n, "take vehicle_kinematics");
}

/* Runs terrain step n if every vehicle's input is there; else says what is missing. */
static bool try_step(terrain *t, int64_t n, char *missing, size_t size) {
  const options *o = t->opt;
  const int64_t time_ns = n * o->period_ns;
  const uint64_t held = (uint64_t)(time_ns / o->vehicle_period_ns);
  for (size_t v = 0; v < o->vehicle_count; ++v) {
    if (!kin_find(&t->kinematics[v], held)) {
      snprintf(missing, size, "vehicle_kinematics step %" PRIu64 " for %s", held, o->vehicles[v]);
      return false;
    }
  }
  cosim_TerrainState out;
  memset(&out, 0, sizeof out);
  out.step = (uint64_t)n;
  out.sim_time_ns = time_ns;
  for (size_t v = 0; v < o->vehicle_count; ++v) {
    const double x = kin_find(&t->kinematics[v], held)->position_m;
    const floor_segment *seg = floor_at(o->segments, o->segment_count, x);
    snprintf(out.vehicle_id, sizeof out.vehicle_id, "%s", o->vehicles[v]);
    out.slope_rad = seg->slope_rad;
    out.rolling_coefficient = seg->rolling_coefficient;
    dds_check(dds_write(t->terrain_writer, &out), "write terrain_state");
  }
  const uint64_t keep_from = (uint64_t)((time_ns + o->period_ns) / o->vehicle_period_ns);
  for (size_t v = 0; v < o->vehicle_count; ++v) kin_release_before(&t->kinematics[v], keep_from);
  return true;
}

static void wait_slice(terrain *t, dds_duration_t timeout) {
  dds_return_t rc = dds_waitset_wait(t->waitset, NULL, 0, timeout);
  dds_check(rc, "waitset wait");
}

/* Leaves: everything written acknowledged (bounded), then EXITED (or FAILED). */
static int leave(terrain *t, int code, int32_t state, int64_t last_step, const char *message) {
  const options *o = t->opt;
  dds_return_t rc = dds_wait_for_acks(t->terrain_writer, kAckTimeout);
  if (rc != DDS_RETCODE_OK)
    fprintf(stderr, PROGRAM ": terrain_state: not every sample was acknowledged (%s)\n",
            dds_strretcode(rc));
  publish_status(t, state, last_step, last_step >= 0 ? last_step * o->period_ns : -1, message, "",
                 -1);
  (void)dds_wait_for_acks(t->status_writer, DDS_SECS(2));
  dds_delete(t->participant);
  return code;
}

static int run(terrain *t) {
  const options *o = t->opt;
  char why[512];
  publish_status(t, ST_JOINING, -1, -1, "", "", -1);

  /* Admission: matched, READY, then START of this run. */
  const dds_time_t join_deadline = now_mono() + o->join_timeout_ns;
  bool ready_sent = false;
  while (!t->started) {
    poll_control(t);
    if (interrupted) return leave(t, EXIT_INTERRUPTED, ST_EXITED, -1, "interrupted");
    if (t->abort) {
      fprintf(stderr, PROGRAM ": run aborted by the orchestrator: %s\n", t->abort_reason);
      return leave(t, EXIT_ABORTED, ST_EXITED, -1, "");
    }
    if (t->stop) return leave(t, EXIT_OK, ST_EXITED, -1, "");
    if (t->started) break;
    const char *missing = ready_sent ? "" : unmatched(t, why, sizeof why);
    if (!ready_sent && missing[0] == '\0') {
      publish_status(t, ST_READY, -1, -1, "", "", -1);
      ready_sent = true;
      /* matches no longer matter: stop waking up for them */
      dds_waitset_detach(t->waitset, t->terrain_writer);
      dds_waitset_detach(t->waitset, t->kinematics_reader);
      if (o->verbose) fprintf(stderr, PROGRAM ": matched every peer; ready\n");
    }
    if (now_mono() > join_deadline) {
      char message[600];
      snprintf(message, sizeof message, "not admitted within %g s: %s",
               (double)o->join_timeout_ns / 1e9,
               ready_sent ? "no START from the orchestrator" : missing);
      fprintf(stderr, PROGRAM ": %s\n", message);
      return leave(t, EXIT_TIMEOUT, ST_FAILED, -1, message);
    }
    wait_slice(t, kWaitSlice);
  }

  if (!in_admitted(t->admitted, t->own_prefix)) {
    fprintf(stderr,
            PROGRAM ": refused by the orchestrator: role terrain is already taken in run %s\n",
            o->run_id);
    dds_delete(t->participant);
    return EXIT_REFUSED;
  }

  /* The run. */
  const int64_t last_step = o->max_time_ns / o->period_ns;
  int64_t next = 0;
  publish_status(t, ST_RUNNING, -1, -1, "", "", -1);
  const dds_time_t wall_start = now_mono();
  dds_time_t last_progress = wall_start, last_report = wall_start;
  bool done = false;
  if (o->verbose)
    fprintf(stderr, PROGRAM ": started as %s (admitted: %s); last step %" PRId64 "\n",
            t->own_prefix, t->admitted[0] ? t->admitted : "everyone", last_step);
  while (!t->stop && !t->abort && !interrupted) {
    drain_kinematics(t);
    bool advanced = false;
    while (!done && try_step(t, next, why, sizeof why)) {
      ++next;
      advanced = true;
      if (next > last_step) done = true;
    }
    const dds_time_t now = now_mono();
    if (advanced) last_progress = now;
    if (done && advanced) {
      publish_status(t, ST_FINISHED, next - 1, (next - 1) * o->period_ns, "", "", -1);
      if (o->verbose)
        fprintf(stderr, PROGRAM ": finished step %" PRId64 " after %.3f s\n", next - 1,
                (double)(now - wall_start) / 1e9);
    } else if (!done && now - last_report > kProgressInterval) {
      /* not done and not advancing further: blocked on the kinematics of step `next` */
      publish_status(t, ST_RUNNING, next - 1, next > 0 ? (next - 1) * o->period_ns : -1, "",
                     "vehicle_kinematics", next * o->period_ns / o->vehicle_period_ns);
      last_report = now;
    }
    if (!done && !advanced && now - last_progress > o->step_timeout_ns) {
      char message[600];
      snprintf(message, sizeof message, "step %" PRId64 " waiting for %s", next, why);
      fprintf(stderr, PROGRAM ": step %" PRId64 " timed out after %g s waiting for %s\n", next,
              (double)o->step_timeout_ns / 1e9, why);
      return leave(t, EXIT_TIMEOUT, ST_FAILED, next - 1, message);
    }
    if (!advanced) wait_slice(t, kWaitSlice);
    poll_control(t);
  }
  if (o->verbose)
    fprintf(stderr, PROGRAM ": %s after step %" PRId64 " (%.3f s of wall time)\n",
            interrupted ? "interrupted"
            : t->abort  ? "aborted"
                        : "stopped",
            next - 1, (double)(now_mono() - wall_start) / 1e9);
  if (interrupted) return leave(t, EXIT_INTERRUPTED, ST_EXITED, next - 1, "interrupted");
  if (t->abort) {
    fprintf(stderr, PROGRAM ": run aborted by the orchestrator: %s\n", t->abort_reason);
    return leave(t, EXIT_ABORTED, ST_EXITED, next - 1, "");
  }
  return leave(t, EXIT_OK, ST_EXITED, next - 1, "");
}

int main(int argc, char **argv) {
  options opt;
  parse_options(argc, argv, &opt);

  struct sigaction action;
  memset(&action, 0, sizeof action);
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, NULL);
  sigaction(SIGTERM, &action, NULL);

  terrain t;
  memset(&t, 0, sizeof t);
  t.opt = &opt;
  t.final_time_ns = -1;
  t.kinematics = calloc(opt.vehicle_count, sizeof *t.kinematics);
  create_entities(&t);
  return run(&t);
}
