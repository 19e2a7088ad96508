/* Fault injection between the simulator's CAN encoder and the socket.
 *
 * Faults are chosen per sample, at most one per sample, so that every
 * injected fault has one predictable effect on the receiving node and the
 * counts can be compared exactly. The first sample and the last
 * VSR_FAULT_TAIL samples are never faulted (the node needs a start, a loss at
 * the very end is invisible, and a broken sample is given up only when later
 * samples have completed).
 * With probabilities (per sample) drop, corrupt, dup, reorder, one uniform
 * draw picks:
 *
 *   drop     the whole sample is not sent (all its frames, MAG included).
 *   corrupt  one random bit of the payload of one random frame of the sample
 *            is flipped (the frame then fails its CRC: CRC-8 and CRC-16 catch
 *            every single-bit error). If that frame is essential (not MAG) the
 *            sample can no longer complete.
 *   dup      one random frame of the sample is sent twice, back to back.
 *   reorder  classic CAN: two adjacent frames of the sample are swapped (the
 *            sample still completes; assemblers must accept any order).
 *            CAN FD (one frame per sample): the sample's frame is sent after
 *            the next sample's frame (which is then not faulted itself).
 *
 * burst=N, bursts=K: K bursts of N foreign frames each (random identifiers
 * that are not the IMU's, random lengths and bytes, classic frames, plus FD
 * frames when the bus is FD), sent back to back before a random sample.
 *
 * Random choices come from a seeded generator: same seed, same faults. */
#ifndef VERSOR_HOST_FAULTS_H
#define VERSOR_HOST_FAULTS_H

#include <stddef.h>
#include <stdint.h>
#include <linux/can.h>
#include "rng.h"

typedef struct {
    double drop, corrupt, dup, reorder; /* per-sample probabilities, sum <= 1 */
    uint32_t burst;                      /* frames per burst */
    uint32_t bursts;                     /* number of bursts (default 1 when burst > 0) */
} vsr_fault_cfg;

typedef struct {
    uint64_t samples;                /* samples offered by the encoder */
    uint64_t frames_in;              /* frames offered by the encoder */
    uint64_t frames_out;             /* frames handed on (duplicates and foreign included) */
    uint64_t drop_samples, drop_frames;
    uint64_t corrupt_frames;         /* frames with a flipped bit */
    uint64_t corrupt_broken;         /* ... of which essential: that sample cannot complete */
    uint64_t dup_frames;             /* extra copies sent */
    uint64_t reorder_within;         /* classic: swaps inside a sample */
    uint64_t reorder_across;         /* FD: a sample sent after its successor */
    uint64_t bursts, burst_frames;
} vsr_fault_counts;

/* One frame on its way out. */
typedef struct {
    struct canfd_frame f;            /* classic frames use f.len <= 8 */
    uint8_t fd;                      /* 1: send as CAN FD */
    uint8_t essential;               /* 0 for frames a sample may lack (MAG) */
} vsr_out_frame;

#define VSR_FAULT_TAIL 3            /* last samples never faulted */
#define VSR_FAULT_MAX_OUT 4096       /* frames vsr_faults_sample can emit at once (bursts included) */

typedef struct {
    vsr_fault_cfg c;
    vsr_fault_counts n;
    vsr_rng rng;
    uint64_t n_samples, index;
    uint64_t *burst_at;              /* sorted sample indices where a burst goes */
    uint32_t burst_next;
    int fd_bus;
    const uint32_t *own_ids;
    size_t n_own;
    vsr_out_frame held;              /* FD reorder: the frame sent after the next sample */
    int have_held;
} vsr_faults;

/* Parses "drop=P,corrupt=P,dup=P,reorder=P,burst=N,bursts=K" (any subset). 0 ok, -1 bad text. */
int vsr_fault_cfg_parse(vsr_fault_cfg *c, const char *text);
/* n_samples: how many samples will be offered; own_ids: the IMU identifiers (never used for foreign frames). */
int vsr_faults_init(vsr_faults *f, const vsr_fault_cfg *c, uint64_t seed, uint64_t n_samples,
                    int fd_bus, const uint32_t *own_ids, size_t n_own);
void vsr_faults_free(vsr_faults *f);
/* Takes the frames of the next sample; writes the frames to send now to out (at most
 * VSR_FAULT_MAX_OUT) and returns how many. */
size_t vsr_faults_sample(vsr_faults *f, const vsr_out_frame *in, size_t n_in, vsr_out_frame *out);
/* Emits anything still held (call after the last sample). */
size_t vsr_faults_flush(vsr_faults *f, vsr_out_frame *out);

#endif
