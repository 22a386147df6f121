/* The run-control protocol of a cosim participant, in C on Eclipse Cyclone DDS: what every
 * participant does whatever role it plays (docs/participants.md, sections 3 to 7; the
 * built-in hosts are common/src/host.cpp). Shared by the external participants in
 * tests/interop (cosim-cyclone-terrain, cosim-cyclone-speed-controller), which add their
 * step topics and their model:
 *
 *   status JOINING -> (every step writer matched its readers, every step reader a writer)
 *   READY -> START for --run-id (own GUID prefix among `admitted`, else refused) -> steps
 *   n = 0 .. floor(T/P), each as soon as its inputs are there, RUNNING reports with
 *   waiting_topic / waiting_step -> FINISHED -> STOP (steps up to its final time completed
 *   first) or ABORT -> every sample acknowledged -> EXITED.
 *
 * Every reader and writer is in the DDS partition named by the run id (section 3), or in
 * the default partition with --default-partition (a run started with that flag).  *
 * Exit codes: 0 stopped, 1 a DDS error, 2 bad command line (one line "PROGRAM: problem"),
 * 3 no START, or a step's input missing, within the timeouts, 4 aborted, 5 refused (the
 * name is taken), 130 interrupted (SIGINT, SIGTERM). */
#ifndef COSIM_CYCLONE_HOST_H
#define COSIM_CYCLONE_HOST_H

#include <getopt.h>
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include "dds/dds.h"

enum {
  HOST_EXIT_OK = 0,
  HOST_EXIT_FAILED = 1,
  HOST_EXIT_USAGE = 2,
  HOST_EXIT_TIMEOUT = 3,
  HOST_EXIT_ABORTED = 4,
  HOST_EXIT_REFUSED = 5,
  HOST_EXIT_INTERRUPTED = 130
};

/* ------------------------------------------------------------------ messages, errors */

/* The program's name, which starts every message. Set it first thing in main(). */
void host_set_program(const char *program);
const char *host_program(void);

/* Prints "PROGRAM: <message>" on one line and exits 2. */
_Noreturn void host_usage_error(const char *format, ...) __attribute__((format(printf, 1, 2)));
/* A failed DDS call: "PROGRAM: WHAT: reason", exit 1. */
void host_check(dds_return_t rc, const char *what);
/* realloc that exits 1 when memory runs out. */
void *host_realloc(void *pointer, size_t size);

/* ------------------------------------------------------------------ command line */

/* The options every participant takes. */
typedef struct host_options {
  int domain;
  const char *run_id;
  bool default_partition; /* --default-partition: meet the run in DDS's default partition */
  const char *name;
  int64_t period_ns;
  int64_t max_time_ns;
  char **vehicles; /* --vehicles, in order: the order samples are written in */
  size_t vehicle_count;
  int readers;             /* readers each step writer must match before READY (default 2) */
  int64_t join_timeout_ns; /* no START (or no peers) within this: exit 3 */
  int64_t step_timeout_ns; /* a step's input missing for this long: exit 3 */
  bool verbose;
} host_options;

/* An integer option value in [min, max], else a usage error naming --OPTION. */
int64_t host_parse_int(const char *option, const char *text, int64_t min, int64_t max);

/* The program's own options: getopt_long entries (codes from 1 up to 57, i.e. below ':',
 * so that they differ from getopt's ':' and '?' and from the common options' codes from
 * HOST_OPTION_BASE on), a handler for them, and the --help text. */
enum { HOST_OPTION_BASE = 1000 };
typedef struct host_command_line {
  const struct option *options; /* terminated by {NULL, 0, NULL, 0}; may be NULL */
  void (*handle)(int code, const char *value, void *context);
  void *context;
  const char *usage; /* printed by --help, after "usage: PROGRAM " */
} host_command_line;

/* Parses argv: --domain D --run-id ID --name NAME --period-ns P --max-time-ns T
 * --vehicles ev1[,ev2...] [--readers K] [--join-timeout-ns N] [--step-timeout-ns N]
 * [--verbose] [--help], and the program's own options. Checks that every common option
 * that is required was given (the program checks its own afterwards). */
void host_parse_command_line(int argc, char **argv, host_options *o, const host_command_line *own);

/* Index of a vehicle id in --vehicles, or -1. */
int host_vehicle_index(const host_options *o, const char *id);

/* ------------------------------------------------------------------ held inputs */

/* One input value of one vehicle by the producer's step, held until the step that needs
 * it ran. take() hands samples over grouped by instance, not in write order: order comes
 * only from the step stamp. */
typedef struct host_held_entry {
  uint64_t step;
  double value;
} host_held_entry;

typedef struct host_held {
  host_held_entry *entries;
  size_t count, capacity;
} host_held;

/* Stores the value of `step` (a repeat replaces, as InputPort::deliver does). */
void host_held_store(host_held *b, uint64_t step, double value);
/* The value of `step`, or NULL. */
const double *host_held_find(const host_held *b, uint64_t step);
/* Drops every step before `keep_from`. */
void host_held_release_before(host_held *b, uint64_t keep_from);

/* ------------------------------------------------------------------ the participant */

typedef struct host host;

/* Why a step cannot run yet: a text for messages ("TOPIC step N for VEHICLE") and the
 * topic / producer step for the status's waiting_topic / waiting_step. */
typedef struct host_wait {
  char text[256];
  char topic[64];
  int64_t step;
} host_wait;

/* What the program does in the run: `drain` takes every sample that arrived on its
 * readers into its own buffers (samples come grouped by instance, not in write order:
 * only the step stamp orders them); `try_step` runs step n if every input it needs is
 * held (it writes one sample per vehicle, in --vehicles order, and releases what no later
 * step needs) and returns true, else it fills `wait` and returns false. */
typedef struct host_stepper {
  void *context;
  void (*drain)(void *context);
  bool (*try_step)(void *context, int64_t n, host_wait *wait);
} host_stepper;

/* The participant in --domain, named --name, with the control endpoints
 * (participant_status, run_control) and a wait set. `role` is the status's role (for a
 * component of a registered kind: its kind). Installs the SIGINT / SIGTERM handlers. */
host *host_create(const host_options *o, const char *role);
dds_entity_t host_participant(const host *h);

/* A step topic's reader / writer (RELIABLE, KEEP_ALL, VOLATILE), which READY waits for:
 * a reader until it matched a writer, a writer until it matched --readers readers.
 * `topic_name` names it in messages. */
dds_entity_t host_step_reader(host *h, dds_entity_t topic, const char *topic_name);
dds_entity_t host_step_writer(host *h, dds_entity_t topic, const char *topic_name);

/* Whether a sample's writer belongs to an admitted participant (from START's `admitted`
 * list of GUID prefixes; decided once per writer, with one message when it is not). */
bool host_writer_admitted(host *h, dds_entity_t reader, dds_instance_handle_t publication);

/* One message for a rejected sample: "PROGRAM: rejected sample on TOPIC (vehicle 'V',
 * step N): PROBLEM". */
void host_reject(const char *topic_name, const char *vehicle_id, uint64_t step,
                 const char *problem);

/* Joins, waits for START, steps, leaves; returns the exit code. Deletes the participant
 * and frees `h`. */
int host_run(host *h, const host_stepper *stepper);

#endif
