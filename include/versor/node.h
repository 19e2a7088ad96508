/* The firmware IMU node's logic (docs/can.md, docs/lcm.md):
 * CAN frames in, attitude records out. Portable: real firmware and the host
 * harness (host_sim/) link this same code and only wire it to a CAN driver
 * and a telemetry link.
 *
 *   frames --vsr_can_asm--> samples --time checks--> vsr_att --> vsr_node_output
 *
 * Time comes from the sensor's timestamps, never from arrival times: the
 * integrator advances by the elapsed sensor time (the classic u32 us clock
 * unwrapped to u64, so the 71.6-minute wrap is invisible; a silence longer
 * than 2^31 us, 35.8 min, unwraps backwards: u32 time cannot tell; a
 * stream of sensor-invalid samples is no silence, however long). Duplicates are
 * dropped, time going backwards is rejected, gaps of up to bridge_max samples
 * are bridged (DEGRADED), longer gaps, resynchronisation and stale input make
 * the attitude INVALID until healthy_n healthy samples have passed. Every
 * reject is counted (vsr_node_health). The output never holds NaN.
 * Fixed size, caller-allocated, no allocation; bounded work per frame.
 *
 * Attitude convention: q_nb maps body vectors to the navigation frame (NED by
 * default), v_n = q_nb v_b q_nb^-1 (seed 3.3, 4.4); rates are body-frame. */
#ifndef VERSOR_NODE_H
#define VERSOR_NODE_H

#include "types.h"
#include "att.h"
#include "can_imu.h"

/* Output status; the numbers are LCM attitude_t's status values. */
typedef enum {
    VSR_NODE_VALID    = 0,   /* healthy input, attitude propagated */
    VSR_NODE_DEGRADED = 1,   /* propagated, but a gap was bridged, a value clipped or a
                                sensor-invalid sample skipped, and healthy_n healthy samples
                                have not passed since that, counting only those after INVALID
                                ended (INVALID counts down first: up to 2 healthy_n in all) */
    VSR_NODE_INVALID  = 2    /* start-up, long gap, stale input, resync, a step the
                                integrator refused (att_rejected), more than bridge_max
                                sensor-invalid samples in a row, or a numeric fault
                                within the last healthy_n samples: do not trust */
} vsr_node_status;

typedef struct {
    vsr_can_asm_config can;   /* encoding (can.kind: VSR_IMU_RATE classic, VSR_IMU_DELTA FD),
                                 identifiers, assembler timeout */
    vsr_att_method method;    /* default VSR_ATT_CONING2 for both encodings (classic rates
                                 go through att's cubic increment reconstruction) */
    vsr_att_recon  recon;     /* rate reconstruction for classic input, default CUBIC */
    vsr_quat q0_nb;           /* attitude at the first sample's time; identity default */
    uint32_t period_us;       /* nominal sample period; 0 (default) = learn it as the
                                 median of the first 8 consecutive-seq intervals (long
                                 gaps included, up to 2^32 - 1 us: a sensor slower than
                                 10 Hz has long gaps only up to its 9th sample; the
                                 mean of the 4th and 5th shortest: unbiased under
                                 symmetric jitter, and 3 stretched or shortened
                                 intervals of the 8 do not move it far), and learn it
                                 again when 8 such intervals in a row are each off it
                                 by a factor of 2 or more and all within half a period
                                 of their own median (a sensor whose rate changed:
                                 period_changes). Until then the intervals of a sensor
                                 bridge_max + 1.5 or more times slower are long gaps;
                                 a change by less than 2 is never relearned and makes
                                 no gaps of its own, but lost samples are still counted
                                 against the old period (the smaller of the seq's and
                                 the time's count): a faster sensor's losses can go
                                 unbridged (FD: their increments are not held), and a
                                 slower one's become a long gap at fewer than
                                 bridge_max lost. Jitter up to +-33 % never relearns.
                                 A configured period is never relearned */
    uint16_t bridge_max;      /* gaps of up to this many missing samples (by seq, capped by
                                 the elapsed time: jitter is no gap) are bridged, and up to
                                 this many sensor-invalid ones in a row; default 5 */
    uint16_t healthy_n;       /* healthy samples before DEGRADED/INVALID clear; default 20 */
    uint16_t resync_n;        /* consecutive, mutually consistent samples older than the
                                 current time that make the node accept them as its new
                                 timeline (sensor reset, or a bogus jump ahead); default 5.
                                 Old samples (seq already counted, below) join such a run
                                 only once the timeline has taken or counted invalid
                                 nothing for stale_us: late copies and replays never
                                 resync a live stream (but a
                                 classic replay older than 2^15 samples is beyond the u16
                                 seq's window and looks like a restarted sensor) */
    uint32_t max_gap_us;      /* any interval longer than this is a long gap; 0 (default)
                                 = automatic: 100 ms while the period is unknown, then
                                 only the bridge_max rule. Also bounds the spacing
                                 within a resync run (automatic: bridge_max + 2 periods) */
    uint32_t stale_us;        /* no sample used for this long (host time) = stale: taken, or
                                 counted invalid in time order (repeats, late copies and
                                 replays do not count); 0 (default)
                                 = automatic: max(50 ms, 4 (bridge_max + 1) periods).
                                 Also the quiet time before old samples may resync */
} vsr_node_config;

/* Defaults for an encoding (VSR_IMU_RATE classic or VSR_IMU_DELTA FD). */
vsr_node_config vsr_node_config_default(vsr_imu_kind kind);

/* One attitude record: what the node publishes per processed sample. */
typedef struct {
    vsr_quat q_nb;            /* body -> NED attitude at sample_time_us, unit */
    vsr_vec3 rate_b;          /* body rate, rad/s: the gyro (classic); FD: dtheta over the
                                 interval it covers (dt_s, or dt_s / (bridged + 1)), the
                                 period after a long gap (zero while it is unknown) */
    uint8_t  status;          /* vsr_node_status */
    uint32_t seq;             /* sample seq, unwrapped (the classic u16 extended to u32) */
    uint64_t sample_time_us;  /* sensor time, unwrapped (classic u32 extended to u64) */
    uint64_t rx_time_us;      /* host time of the frame that completed the sample
                                 (also when the assembler held it behind an older
                                 incomplete one and a later frame or poll released it) */
    float    dt_s;            /* sensor time integrated for this sample, s (0: none; FD
                                 after a long gap: the whole gap, though only the
                                 sample's own dtheta is applied) */
    uint16_t bridged;         /* missing samples bridged just before this one */
    bool     integrated;      /* false: the sample was not used for the attitude
                                 (first sample, sensor-invalid, classic after a long gap,
                                 a step the integrator refused; dt_s is then 0) */
    vsr_imu_sample sample;    /* the decoded sample (wire time_us/seq, raw flags) */
    bool     has_mag;         /* mag_b holds the newest magnetometer reading (of a sample
                                 in time order: dropped repeats and late copies do not
                                 replace it; a MAG frame that came late counts only while
                                 its sample is the newest in time order). An invalid reading
                                 inside a sample keeps the previous one; a late MAG frame
                                 marked invalid clears it */
    vsr_vec3 mag_b;           /* uT; from this sample or a MAG frame that came late */
    uint32_t mag_seq;         /* wire seq of the sample the reading was latched with */
} vsr_node_output;

/* Health counters (LCM node_health_t). Frame-level classes are in can; the
 * sample-level ones here. All are u32 totals that wrap at 2^32 (can_imu.h),
 * except samples_lost, which stops at 0xFFFFFFFF (one seq jump may add
 * almost 2^32). Accounting, at any time:
 *   can.frames_rx  == can.frames_used + vsr_can_asm_rejected(&can) + can.frames_pending
 *   can.samples_ok == samples_in (+ samples still in the assembler queue, normally 0)
 *   samples_in     == samples_ok + dup_samples + time_backwards + samples_invalid
 * and for a sender whose seq and time both advance by one sample per sample,
 * whatever the bus does to its samples (loses, repeats, reorders, delays them),
 * every seq from the first received to the newest is exactly one of
 * samples_ok, samples_invalid, time_backwards (with a seq ahead of every seq
 * counted before it) or samples_lost. A seq is counted when it or a later one
 * arrives: one arriving after a later one stays lost (it is time_backwards),
 * a repeat is dup_samples or time_backwards.
 * One exception, which the protocol cannot tell from a sensor that restarted
 * on its old timeline: resync_n mutually consistent old samples (seq and time
 * behind) that arrive after the timeline has taken or counted invalid nothing
 * for stale_us are taken as the new timeline (resyncs), and the count restarts at the one
 * taken: each seq from it to the newest counted before counts twice (once the
 * stream is past it again). Old samples arriving sooner never do this. */
typedef struct {
    vsr_can_asm_stats can;
    uint32_t samples_in;       /* samples from the assembler */
    uint32_t samples_ok;       /* accepted in time order (integrated, or used to start) */
    uint32_t samples_lost;     /* seqs passed over: a later seq arrived first (by time when
                                  the seq is inconsistent, e.g. not ahead of the newest) */
    uint32_t dup_samples;      /* same seq and time as the newest sample taken (for a
                                  sensor-invalid one: taken or counted invalid): dropped */
    uint32_t time_backwards;   /* time not after the newest sample taken or counted
                                  invalid: dropped (resync_n consistent ones: a resync) */
    uint32_t samples_invalid;  /* sensor fault flag or gyro/dtheta invalid: not integrated */
    uint32_t samples_clipped;  /* samples taken with gyro/dtheta clip bits set: integrated, DEGRADED */
    uint32_t gaps_bridged;     /* gaps of 1..bridge_max missing samples (by seq, capped by
                                  time), bridged */
    uint32_t gaps_long;        /* longer gaps: not integrated across, INVALID */
    uint32_t invalid_periods;  /* times the status entered INVALID (start-up not counted) */
    uint32_t stale_events;     /* times the input went stale */
    uint32_t resyncs;          /* timeline restarts after resync_n older samples */
    uint32_t time_wraps;       /* classic u32 us wraps crossed */
    uint32_t att_rejected;     /* samples the integrator refused (too large a step) */
    uint32_t numeric_faults;   /* non-finite attitude caught and replaced (never expected) */
    uint32_t output_overruns;  /* records dropped because nobody popped them */
    uint32_t period_us;        /* the sample period in use (0 while still learning) */
    uint32_t period_changes;   /* times a learned period was learned again (config period_us) */
    uint8_t  status;           /* current vsr_node_status */
} vsr_node_health;

#define VSR_NODE_QUEUE 4u      /* output records waiting for vsr_node_pop_output */
#define VSR_NODE_LEARN_N 8u    /* consecutive-seq intervals the period is learned from */

/* The node (fields are not part of the contract). */
typedef struct {
    vsr_node_config cfg;
    vsr_can_asm can;
    vsr_att att;
    vsr_node_health h;
    vsr_node_output out[VSR_NODE_QUEUE];
    uint8_t  out_head, out_count;
    uint8_t  last_idx;        /* out[] slot of the newest record: only the next
                                 record can overwrite it, and that one is newer */
    bool     have_prev, have_last, stale;
    uint64_t raw_prev;        /* previous accepted sample: wire time (classic: u32 value) */
    uint64_t t_prev;          /* ... unwrapped */
    uint16_t seq_raw_prev;
    uint32_t seq_prev;        /* ... unwrapped seq */
    uint64_t rx_last;         /* host time of the last sample */
    uint64_t rx_ok;           /* host time of the last sample in time order (taken or invalid) */
    uint32_t learn[VSR_NODE_LEARN_N];   /* the intervals seen while learning, sorted */
    uint8_t  learn_n;
    uint16_t invalid_left, degraded_left;
    uint16_t invalid_run;     /* sensor-invalid samples since the last one taken */
    bool     have_top;
    uint32_t seq_top;         /* the books: every seq up to this one is counted once */
    uint64_t front_raw;       /* the newest sample taken or counted invalid: wire time */
    uint64_t front_t;         /* ... unwrapped (classic time unwraps from it) */
    uint32_t front_seq;       /* ... and wire seq */
    bool     cand;            /* resync candidate timeline */
    uint64_t cand_raw;
    uint16_t cand_n;
    vsr_quat q_good;
    vsr_vec3 rate_last;
    bool     has_mag;
    vsr_vec3 mag_b;
    uint32_t mag_seq;
    float    dt_carry;        /* s: what rounding the microsecond intervals to float
                                 left out so far, fed into the next interval */
} vsr_node;

/* Initialises n (cfg NULL: classic defaults). Returns false, and uses every
 * default of cfg->can.kind (classic when that is invalid too), when cfg is
 * invalid: method or recon out of range, q0_nb zero or non-finite,
 * healthy_n or resync_n 0, bridge_max above 255, a nonzero max_gap_us below
 * period_us, or an invalid assembler part (can: kind, identifiers,
 * timeout_us 0, max_hold of VSR_CAN_ASM_SLOTS or more). */
bool vsr_node_init(vsr_node *n, const vsr_node_config *cfg);
/* Feeds one received frame (rx_time_us: host monotonic us). Returns the
 * number of new output records (usually 0 or 1; more when held samples are
 * released together). Any frame, any sequence, any time is safe. */
size_t vsr_node_push_frame(vsr_node *n, const vsr_can_frame *f, uint64_t rx_time_us);
/* Call when no frame arrived for a while: gives up timed-out partial samples
 * (may release held ones: returns new records) and detects stale input. A
 * sample it releases is taken as received at now_us (the input counts as
 * live then), so poll at least every can.timeout_us or so while the bus is
 * quiet: a poll long after the frames arrived makes a silence look shorter. */
size_t vsr_node_poll(vsr_node *n, uint64_t now_us);
/* Takes the oldest output record; false when none. */
bool vsr_node_pop_output(vsr_node *n, vsr_node_output *out);
/* Output records waiting. */
size_t vsr_node_outputs_ready(const vsr_node *n);
/* The newest record produced (popped or not); NULL before the first. The
 * pointer is into n: valid until the next vsr_node_push_frame, which may
 * overwrite it. */
const vsr_node_output *vsr_node_latest(const vsr_node *n);
/* Counters, including the assembler's. */
const vsr_node_health *vsr_node_get_health(const vsr_node *n);
/* Current status (also after stale input, with no new record). */
vsr_node_status vsr_node_get_status(const vsr_node *n);
/* Current q_nb. */
vsr_quat vsr_node_attitude(const vsr_node *n);
/* Replaces the attitude (e.g. from an external alignment), keeping time and
 * counters. Returns false and changes nothing for a zero or non-finite q_nb. */
bool vsr_node_set_attitude(vsr_node *n, vsr_quat q_nb);
/* "valid", "degraded", "invalid". */
const char *vsr_node_status_name(vsr_node_status s);

#endif
