/* The run-control protocol shared by the external Cyclone DDS participants (see
 * cyclone_host.h). */
#define _POSIX_C_SOURCE 200809L

#include "cyclone_host.h"

#include <inttypes.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "control.h"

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

/* ------------------------------------------------------------------ messages, errors */

static const char *program_name = "cosim-cyclone";

void host_set_program(const char *program) { program_name = program; }
const char *host_program(void) { return program_name; }

_Noreturn void host_usage_error(const char *format, ...) {
  va_list args;
  va_start(args, format);
  fprintf(stderr, "%s: ", program_name);
  vfprintf(stderr, format, args);
  fputc('\n', stderr);
  va_end(args);
  exit(HOST_EXIT_USAGE);
}

void host_check(dds_return_t rc, const char *what) {
  if (rc < 0) {
    fprintf(stderr, "%s: %s: %s\n", program_name, what, dds_strretcode(rc));
    exit(HOST_EXIT_FAILED);
  }
}

static _Noreturn void out_of_memory(void) {
  fprintf(stderr, "%s: out of memory\n", program_name);
  exit(HOST_EXIT_FAILED);
}

void *host_realloc(void *pointer, size_t size) {
  void *out = realloc(pointer, size);
  if (!out && size > 0) out_of_memory();
  return out;
}

/* ------------------------------------------------------------------ command line */

int64_t host_parse_int(const char *option, const char *text, int64_t min, int64_t max) {
  char *end = NULL;
  long long value = strtoll(text, &end, 10);
  if (end == text || *end != '\0') host_usage_error("--%s: '%s' is not an integer", option, text);
  if (value < min || value > max)
    host_usage_error("--%s: %lld is out of range [%" PRId64 ", %" PRId64 "]", option, value, min,
                     max);
  return (int64_t)value;
}

static void parse_vehicles(const char *text, host_options *o) {
  char *copy = strdup(text);
  if (!copy) out_of_memory();
  size_t cap = 1;
  for (const char *p = text; *p; ++p) cap += *p == ',';
  free(o->vehicles); /* a repeated --vehicles: the last one counts */
  o->vehicles = host_realloc(NULL, cap * sizeof *o->vehicles);
  o->vehicle_count = 0;
  /* strtok would skip empty items ("ev1,,ev2"): split by hand */
  char *item = copy;
  for (size_t i = 0; i < cap; ++i) {
    char *comma = strchr(item, ',');
    if (comma) *comma = '\0';
    if (*item == '\0') host_usage_error("--vehicles: empty vehicle id in '%s'", text);
    if (strlen(item) > 32) host_usage_error("--vehicles: '%s' is longer than 32 characters", item);
    for (size_t j = 0; j < o->vehicle_count; ++j)
      if (strcmp(o->vehicles[j], item) == 0) host_usage_error("--vehicles: '%s' given twice", item);
    o->vehicles[o->vehicle_count++] = item;
    item = comma ? comma + 1 : NULL;
  }
}

enum {
  O_DOMAIN = HOST_OPTION_BASE,
  O_RUN_ID,
  O_DEFAULT_PARTITION,
  O_NAME,
  O_PERIOD,
  O_MAXTIME,
  O_VEHICLES,
  O_READERS,
  O_JOIN_TIMEOUT,
  O_STEP_TIMEOUT,
  O_VERBOSE,
  O_HELP
};

static const struct option common_options[] = {
    {"domain", required_argument, NULL, O_DOMAIN},
    {"run-id", required_argument, NULL, O_RUN_ID},
    {"default-partition", no_argument, NULL, O_DEFAULT_PARTITION},
    {"name", required_argument, NULL, O_NAME},
    {"period-ns", required_argument, NULL, O_PERIOD},
    {"max-time-ns", required_argument, NULL, O_MAXTIME},
    {"vehicles", required_argument, NULL, O_VEHICLES},
    {"readers", required_argument, NULL, O_READERS},
    {"join-timeout-ns", required_argument, NULL, O_JOIN_TIMEOUT},
    {"step-timeout-ns", required_argument, NULL, O_STEP_TIMEOUT},
    {"verbose", no_argument, NULL, O_VERBOSE},
    {"help", no_argument, NULL, O_HELP}};

void host_parse_command_line(int argc, char **argv, host_options *o, const host_command_line *own) {
  memset(o, 0, sizeof *o);
  o->domain = 0;
  o->readers = 2;
  o->period_ns = o->max_time_ns = -1;
  o->join_timeout_ns = o->step_timeout_ns = DDS_SECS(30);

  const size_t n_common = sizeof common_options / sizeof common_options[0];
  size_t n_own = 0;
  while (own->options && own->options[n_own].name) ++n_own;
  struct option *all = host_realloc(NULL, (n_common + n_own + 1) * sizeof *all);
  memcpy(all, common_options, sizeof common_options);
  if (n_own) memcpy(all + n_common, own->options, n_own * sizeof *all);
  memset(&all[n_common + n_own], 0, sizeof *all);

  opterr = 0;
  int c;
  while ((c = getopt_long(argc, argv, ":", all, NULL)) != -1) {
    switch (c) {
      case O_DOMAIN:
        o->domain = (int)host_parse_int("domain", optarg, 0, 232);
        break;
      case O_RUN_ID:
        if (*optarg == '\0' || strlen(optarg) > 64)
          host_usage_error("--run-id: give 1 to 64 characters");
        o->run_id = optarg;
        break;
      case O_DEFAULT_PARTITION:
        o->default_partition = true;
        break;
      case O_NAME:
        if (*optarg == '\0' || strlen(optarg) > 64)
          host_usage_error("--name: give 1 to 64 characters");
        o->name = optarg;
        break;
      case O_PERIOD:
        o->period_ns = host_parse_int("period-ns", optarg, 1, INT64_MAX);
        break;
      case O_MAXTIME:
        o->max_time_ns = host_parse_int("max-time-ns", optarg, 0, INT64_MAX);
        break;
      case O_VEHICLES:
        parse_vehicles(optarg, o);
        break;
      case O_READERS:
        o->readers = (int)host_parse_int("readers", optarg, 0, 1000);
        break;
      case O_JOIN_TIMEOUT:
        o->join_timeout_ns = host_parse_int("join-timeout-ns", optarg, 1, INT64_MAX / 2);
        break;
      case O_STEP_TIMEOUT:
        o->step_timeout_ns = host_parse_int("step-timeout-ns", optarg, 1, INT64_MAX / 2);
        break;
      case O_VERBOSE:
        o->verbose = true;
        break;
      case O_HELP:
        printf("usage: %s %s", program_name, own->usage);
        exit(HOST_EXIT_OK);
      case ':':
        host_usage_error("%s needs a value", argv[optind - 1]);
      case '?':
        host_usage_error("unknown option '%s'", argv[optind - 1]);
      default:
        own->handle(c, optarg, own->context);
        break;
    }
  }
  free(all);
  if (optind < argc) host_usage_error("unexpected argument '%s'", argv[optind]);
  if (!o->run_id) host_usage_error("--run-id is required");
  if (!o->name) host_usage_error("--name is required");
  if (o->period_ns < 0) host_usage_error("--period-ns is required");
  if (o->max_time_ns < 0) host_usage_error("--max-time-ns is required");
  if (o->vehicle_count == 0) host_usage_error("--vehicles is required");
}

int host_vehicle_index(const host_options *o, const char *id) {
  for (size_t i = 0; i < o->vehicle_count; ++i)
    if (strcmp(o->vehicles[i], id) == 0) return (int)i;
  return -1;
}

/* ------------------------------------------------------------------ held inputs */

void host_held_store(host_held *b, uint64_t step, double value) {
  for (size_t i = 0; i < b->count; ++i) {
    if (b->entries[i].step == step) { /* a repeat replaces, as InputPort::deliver does */
      b->entries[i].value = value;
      return;
    }
  }
  if (b->count == b->capacity) {
    b->capacity = b->capacity ? 2 * b->capacity : 16;
    b->entries = host_realloc(b->entries, b->capacity * sizeof *b->entries);
  }
  b->entries[b->count++] = (host_held_entry){step, value};
}

const double *host_held_find(const host_held *b, uint64_t step) {
  for (size_t i = 0; i < b->count; ++i)
    if (b->entries[i].step == step) return &b->entries[i].value;
  return NULL;
}

void host_held_release_before(host_held *b, uint64_t keep_from) {
  size_t kept = 0;
  for (size_t i = 0; i < b->count; ++i)
    if (b->entries[i].step >= keep_from) b->entries[kept++] = b->entries[i];
  b->count = kept;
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

/* ------------------------------------------------------------------ the participant */

typedef struct endpoint {
  dds_entity_t entity;
  const char *topic_name;
} endpoint;

struct host {
  const host_options *opt;
  const char *role;
  dds_entity_t participant, publisher, subscriber, waitset;
  dds_entity_t control_reader, control_condition, status_writer;
  endpoint *readers, *writers; /* the step endpoints, in creation order */
  size_t reader_count, writer_count;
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
};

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
static void publish_status(host *h, int32_t state, int64_t last_step, int64_t last_time_ns,
                           const char *message, const char *waiting_topic, int64_t waiting_step) {
  cosim_ParticipantStatus s;
  memset(&s, 0, sizeof s);
  snprintf(s.run_id, sizeof s.run_id, "%s", h->opt->run_id);
  snprintf(s.name, sizeof s.name, "%s", h->opt->name);
  snprintf(s.role, sizeof s.role, "%s", h->role);
  s.state = state;
  s.period_ns = h->opt->period_ns;
  s.last_step = last_step;
  s.last_sim_time_ns = last_time_ns;
  snprintf(s.message, sizeof s.message, "%s", message ? message : "");
  snprintf(s.waiting_topic, sizeof s.waiting_topic, "%s", waiting_topic);
  s.waiting_step = waiting_step;
  host_check(dds_write(h->status_writer, &s), "write participant_status");
}

host *host_create(const host_options *o, const char *role) {
  struct sigaction action;
  memset(&action, 0, sizeof action);
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, NULL);
  sigaction(SIGTERM, &action, NULL);

  host *h = host_realloc(NULL, sizeof *h);
  memset(h, 0, sizeof *h);
  h->opt = o;
  h->role = role;
  h->final_time_ns = -1;

  dds_qos_t *pqos = dds_create_qos();
  dds_qset_entity_name(pqos, o->name); /* what discovery tools show */
  h->participant = dds_create_participant((dds_domainid_t)o->domain, pqos, NULL);
  dds_delete_qos(pqos);
  host_check(h->participant, "create participant");
  dds_guid_t guid;
  host_check(dds_get_guid(h->participant, &guid), "participant GUID");
  guid_prefix_hex(&guid, h->own_prefix);

  /* The run's partition: its run id. Partitions belong to publishers and subscribers. */
  dds_qos_t *partition = dds_create_qos();
  if (!o->default_partition) dds_qset_partition1(partition, o->run_id);
  h->publisher = dds_create_publisher(h->participant, partition, NULL);
  host_check(h->publisher, "create publisher");
  h->subscriber = dds_create_subscriber(h->participant, partition, NULL);
  host_check(h->subscriber, "create subscriber");
  dds_delete_qos(partition);

  dds_entity_t status_topic = dds_create_topic(h->participant, &cosim_ParticipantStatus_desc,
                                               "participant_status", NULL, NULL);
  host_check(status_topic, "create topic participant_status");
  dds_entity_t control_topic =
      dds_create_topic(h->participant, &cosim_RunControl_desc, "run_control", NULL, NULL);
  host_check(control_topic, "create topic run_control");
  dds_qos_t *control_w = control_qos(1), *control_r = control_qos(32);
  /* Leaving unregisters our status instance but does not dispose it: the key is the name,
   * which a refused second claimant shares with the admitted one. */
  dds_qset_writer_data_lifecycle(control_w, false);
  h->status_writer = dds_create_writer(h->publisher, status_topic, control_w, NULL);
  host_check(h->status_writer, "create writer participant_status");
  h->control_reader = dds_create_reader(h->subscriber, control_topic, control_r, NULL);
  host_check(h->control_reader, "create reader run_control");
  dds_delete_qos(control_w);
  dds_delete_qos(control_r);

  /* One wait set: data on any reader, and (while joining) the match statuses. */
  h->waitset = dds_create_waitset(h->participant);
  host_check(h->waitset, "create waitset");
  h->control_condition = dds_create_readcondition(h->control_reader, DDS_ANY_STATE);
  host_check(h->control_condition, "create read condition");
  host_check(dds_waitset_attach(h->waitset, h->control_condition, 0), "attach");
  return h;
}

dds_entity_t host_participant(const host *h) { return h->participant; }

static void add_endpoint(endpoint **list, size_t *count, dds_entity_t entity,
                         const char *topic_name) {
  *list = host_realloc(*list, (*count + 1) * sizeof **list);
  (*list)[(*count)++] = (endpoint){entity, topic_name};
}

dds_entity_t host_step_reader(host *h, dds_entity_t topic, const char *topic_name) {
  dds_qos_t *q = step_qos();
  dds_entity_t reader = dds_create_reader(h->subscriber, topic, q, NULL);
  dds_delete_qos(q);
  char what[128];
  snprintf(what, sizeof what, "create reader %s", topic_name);
  host_check(reader, what);
  dds_entity_t condition = dds_create_readcondition(reader, DDS_ANY_STATE);
  host_check(condition, "create read condition");
  host_check(dds_waitset_attach(h->waitset, condition, 0), "attach");
  host_check(dds_set_status_mask(reader, DDS_SUBSCRIPTION_MATCHED_STATUS), "mask");
  host_check(dds_waitset_attach(h->waitset, reader, 0), "attach");
  add_endpoint(&h->readers, &h->reader_count, reader, topic_name);
  return reader;
}

dds_entity_t host_step_writer(host *h, dds_entity_t topic, const char *topic_name) {
  dds_qos_t *q = step_qos();
  dds_entity_t writer = dds_create_writer(h->publisher, topic, q, NULL);
  dds_delete_qos(q);
  char what[128];
  snprintf(what, sizeof what, "create writer %s", topic_name);
  host_check(writer, what);
  host_check(dds_set_status_mask(writer, DDS_PUBLICATION_MATCHED_STATUS), "mask");
  host_check(dds_waitset_attach(h->waitset, writer, 0), "attach");
  add_endpoint(&h->writers, &h->writer_count, writer, topic_name);
  return writer;
}

/* "" when matched as the topology expects, else what is missing (into buf): writers
 * first, then readers. */
static const char *unmatched(host *h, char *buf, size_t size) {
  for (size_t i = 0; i < h->writer_count; ++i) {
    dds_publication_matched_status_t pub;
    host_check(dds_get_publication_matched_status(h->writers[i].entity, &pub), "matched status");
    if ((int)pub.current_count < h->opt->readers) {
      snprintf(buf, size, "%s has %" PRIu32 " of %d readers", h->writers[i].topic_name,
               pub.current_count, h->opt->readers);
      return buf;
    }
  }
  for (size_t i = 0; i < h->reader_count; ++i) {
    dds_subscription_matched_status_t sub;
    host_check(dds_get_subscription_matched_status(h->readers[i].entity, &sub), "matched status");
    if (sub.current_count < 1) {
      snprintf(buf, size, "%s has no writer", h->readers[i].topic_name);
      return buf;
    }
  }
  return "";
}

#define TAKE_BATCH 64

static void poll_control(host *h) {
  cosim_RunControl samples[TAKE_BATCH];
  void *ptrs[TAKE_BATCH];
  dds_sample_info_t infos[TAKE_BATCH];
  for (int i = 0; i < TAKE_BATCH; ++i) ptrs[i] = &samples[i];
  dds_return_t n;
  while ((n = dds_take(h->control_reader, ptrs, infos, TAKE_BATCH, TAKE_BATCH)) > 0) {
    for (dds_return_t i = 0; i < n; ++i) {
      const cosim_RunControl *c = &samples[i];
      if (!infos[i].valid_data || strcmp(c->run_id, h->opt->run_id) != 0) continue;
      switch (c->command) {
        case CMD_START:
          h->started = true;
          snprintf(h->admitted, sizeof h->admitted, "%s", c->admitted);
          break;
        case CMD_STOP:
          h->stop = true;
          h->final_time_ns = c->final_time_ns;
          break;
        case CMD_ABORT:
          h->abort = true;
          snprintf(h->abort_reason, sizeof h->abort_reason, "%s", c->reason);
          break;
        default:
          break;
      }
    }
  }
  host_check(n, "take run_control");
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

static const char *reader_topic(const host *h, dds_entity_t reader) {
  for (size_t i = 0; i < h->reader_count; ++i)
    if (h->readers[i].entity == reader) return h->readers[i].topic_name;
  return "(unknown topic)";
}

bool host_writer_admitted(host *h, dds_entity_t reader, dds_instance_handle_t publication) {
  for (size_t i = 0; i < h->verdict_count; ++i)
    if (h->verdicts[i].handle == publication) return h->verdicts[i].admitted;
  char prefix[25] = "(unknown)";
  bool ok = h->admitted[0] == '\0';
  dds_builtintopic_endpoint_t *w = dds_get_matched_publication_data(reader, publication);
  if (w) {
    guid_prefix_hex(&w->key, prefix);
    ok = in_admitted(h->admitted, prefix);
    dds_builtintopic_free_endpoint(w);
  }
  if (!ok)
    fprintf(stderr, "%s: rejected samples on %s from participant %s: not an admitted participant\n",
            program_name, reader_topic(h, reader), prefix);
  h->verdicts = host_realloc(h->verdicts, (h->verdict_count + 1) * sizeof *h->verdicts);
  h->verdicts[h->verdict_count++] = (struct writer_verdict){publication, ok};
  return ok;
}

void host_reject(const char *topic_name, const char *vehicle_id, uint64_t step,
                 const char *problem) {
  fprintf(stderr, "%s: rejected sample on %s (vehicle '%s', step %" PRIu64 "): %s\n", program_name,
          topic_name, vehicle_id, step, problem);
}

static void wait_slice(host *h, dds_duration_t timeout) {
  dds_return_t rc = dds_waitset_wait(h->waitset, NULL, 0, timeout);
  host_check(rc, "waitset wait");
}

static void destroy(host *h) {
  dds_delete(h->participant);
  free(h->readers);
  free(h->writers);
  free(h->verdicts);
  free(h);
}

/* Leaves: everything written acknowledged (within one bound for every writer), then
 * EXITED (or FAILED). */
static int leave(host *h, int code, int32_t state, int64_t last_step, const char *message) {
  const host_options *o = h->opt;
  const dds_time_t deadline = now_mono() + kAckTimeout;
  for (size_t i = 0; i < h->writer_count; ++i) {
    const dds_duration_t left = deadline - now_mono();
    dds_return_t rc = dds_wait_for_acks(h->writers[i].entity, left > 0 ? left : 0);
    if (rc != DDS_RETCODE_OK)
      fprintf(stderr, "%s: %s: not every sample was acknowledged (%s)\n", program_name,
              h->writers[i].topic_name, dds_strretcode(rc));
  }
  publish_status(h, state, last_step, last_step >= 0 ? last_step * o->period_ns : -1, message, "",
                 -1);
  (void)dds_wait_for_acks(h->status_writer, DDS_SECS(2));
  destroy(h);
  return code;
}

int host_run(host *h, const host_stepper *stepper) {
  const host_options *o = h->opt;
  char why[512];
  publish_status(h, ST_JOINING, -1, -1, "", "", -1);

  /* Admission: matched, READY, then START of this run. */
  const dds_time_t join_deadline = now_mono() + o->join_timeout_ns;
  bool ready_sent = false;
  while (!h->started) {
    poll_control(h);
    if (interrupted) return leave(h, HOST_EXIT_INTERRUPTED, ST_EXITED, -1, "interrupted");
    if (h->abort) {
      fprintf(stderr, "%s: run aborted by the orchestrator: %s\n", program_name, h->abort_reason);
      return leave(h, HOST_EXIT_ABORTED, ST_EXITED, -1, "");
    }
    if (h->stop) return leave(h, HOST_EXIT_OK, ST_EXITED, -1, "");
    if (h->started) break;
    const char *missing = ready_sent ? "" : unmatched(h, why, sizeof why);
    if (!ready_sent && missing[0] == '\0') {
      publish_status(h, ST_READY, -1, -1, "", "", -1);
      ready_sent = true;
      /* matches no longer matter: stop waking up for them */
      for (size_t i = 0; i < h->writer_count; ++i)
        dds_waitset_detach(h->waitset, h->writers[i].entity);
      for (size_t i = 0; i < h->reader_count; ++i)
        dds_waitset_detach(h->waitset, h->readers[i].entity);
      if (o->verbose) fprintf(stderr, "%s: matched every peer; ready\n", program_name);
    }
    if (now_mono() > join_deadline) {
      char message[600];
      snprintf(message, sizeof message, "not admitted within %g s: %s",
               (double)o->join_timeout_ns / 1e9,
               ready_sent ? "no START from the orchestrator" : missing);
      fprintf(stderr, "%s: %s\n", program_name, message);
      return leave(h, HOST_EXIT_TIMEOUT, ST_FAILED, -1, message);
    }
    wait_slice(h, kWaitSlice);
  }

  if (!in_admitted(h->admitted, h->own_prefix)) {
    fprintf(stderr, "%s: refused by the orchestrator: role %s is already taken in run %s\n",
            program_name, h->role, o->run_id);
    destroy(h);
    return HOST_EXIT_REFUSED;
  }

  /* The run. STOP names its final instant: steps up to it that are not done yet (a
   * participant nobody waits for may be behind) are completed first. */
  const int64_t last_step = o->max_time_ns / o->period_ns;
  int64_t next = 0;
  host_wait wait = {"", "", -1};
  publish_status(h, ST_RUNNING, -1, -1, "", "", -1);
  const dds_time_t wall_start = now_mono();
  dds_time_t last_progress = wall_start, last_report = wall_start;
  bool done = false;
  if (o->verbose)
    fprintf(stderr, "%s: started as %s (admitted: %s); last step %" PRId64 "\n", program_name,
            h->own_prefix, h->admitted[0] ? h->admitted : "everyone", last_step);
  while (!(h->stop && (done || next * o->period_ns > h->final_time_ns)) && !h->abort &&
         !interrupted) {
    stepper->drain(stepper->context);
    bool advanced = false;
    while (!done && stepper->try_step(stepper->context, next, &wait)) {
      ++next;
      advanced = true;
      if (next > last_step) done = true;
    }
    const dds_time_t now = now_mono();
    if (advanced) last_progress = now;
    if (done && advanced) {
      publish_status(h, ST_FINISHED, next - 1, (next - 1) * o->period_ns, "", "", -1);
      if (o->verbose)
        fprintf(stderr, "%s: finished step %" PRId64 " after %.3f s\n", program_name, next - 1,
                (double)(now - wall_start) / 1e9);
    } else if (!done && now - last_report > kProgressInterval) {
      /* not done and not advancing further: blocked on what step `next` waits for */
      publish_status(h, ST_RUNNING, next - 1, next > 0 ? (next - 1) * o->period_ns : -1, "",
                     wait.topic, wait.step);
      last_report = now;
    }
    if (!done && !advanced && now - last_progress > o->step_timeout_ns) {
      char message[600];
      snprintf(message, sizeof message, "step %" PRId64 " waiting for %s", next, wait.text);
      fprintf(stderr, "%s: step %" PRId64 " timed out after %g s waiting for %s\n", program_name,
              next, (double)o->step_timeout_ns / 1e9, wait.text);
      return leave(h, HOST_EXIT_TIMEOUT, ST_FAILED, next - 1, message);
    }
    if (!advanced) wait_slice(h, kWaitSlice);
    poll_control(h);
  }
  if (o->verbose)
    fprintf(stderr, "%s: %s after step %" PRId64 " (%.3f s of wall time)\n", program_name,
            interrupted ? "interrupted"
            : h->abort  ? "aborted"
                        : "stopped",
            next - 1, (double)(now_mono() - wall_start) / 1e9);
  if (interrupted) return leave(h, HOST_EXIT_INTERRUPTED, ST_EXITED, next - 1, "interrupted");
  if (h->abort) {
    fprintf(stderr, "%s: run aborted by the orchestrator: %s\n", program_name, h->abort_reason);
    return leave(h, HOST_EXIT_ABORTED, ST_EXITED, next - 1, "");
  }
  return leave(h, HOST_EXIT_OK, ST_EXITED, next - 1, "");
}
