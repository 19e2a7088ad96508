/* SocketCAN transport for the host harness: raw sockets on a (v)can
 * interface, and the conversion between Linux's struct can_frame /
 * struct canfd_frame and the library's portable vsr_can_frame. */
#ifndef VERSOR_HOST_CANIO_H
#define VERSOR_HOST_CANIO_H

#include <stddef.h>
#include <stdint.h>
#include <sys/types.h>
#include <linux/can.h>
#include "versor/can_imu.h"

typedef struct {
    int fd;
    int fd_frames;          /* CAN_RAW_FD_FRAMES enabled */
    int rcvbuf;             /* SO_RCVBUF as the kernel reports it (bytes) */
} vsr_canio;

/* Opens a raw CAN socket bound to iface. fd_frames: enable CAN FD frames.
 * rx: 0 for a send-only socket (an empty filter: nothing is queued to it);
 * 1 to receive (error frames included), with SO_RCVBUF (SO_RCVBUFFORCE when
 * allowed) of rcvbuf bytes, SO_RXQ_OVFL and SO_TIMESTAMP. Returns 0, or -1 with a message in err. */
int vsr_canio_open(vsr_canio *c, const char *iface, int fd_frames, int rx, int rcvbuf, char *err, size_t errlen);
void vsr_canio_close(vsr_canio *c);

/* Sends one frame (fd: as CAN FD). Waits in poll() while the socket reports
 * ENOBUFS/EAGAIN, up to timeout_ms, counting the retries in *retries.
 * Returns 0 when sent, -1 when it gave up or failed (errno set). */
int vsr_canio_send(vsr_canio *c, const struct canfd_frame *f, int fd, int timeout_ms, uint64_t *retries);

/* Sends n frames with as few system calls as possible (sendmmsg), in order;
 * fd[i]: frame i is CAN FD. Retries on ENOBUFS/EAGAIN as vsr_canio_send.
 * Returns the number sent (< n only when it gave up: the rest are unsent). */
size_t vsr_canio_send_batch(vsr_canio *c, const struct canfd_frame *f, const uint8_t *fd, size_t n,
                            int timeout_ms, uint64_t *retries, uint64_t *syscalls);

/* Linux frame <-> portable frame. nbytes: CAN_MTU or CANFD_MTU, as read.
 * An error frame (CAN_ERR_FLAG) keeps its error class (CAN_ERR_MASK) as the
 * id and VSR_CAN_FLAG_ERR, both ways; the payload is cut to the frame's
 * capacity (8 or 64 bytes). */
void vsr_canio_to_portable(const struct canfd_frame *in, size_t nbytes, vsr_can_frame *out);
/* Returns 1 when the frame is CAN FD (send CANFD_MTU bytes), 0 classic. */
int vsr_canio_from_portable(const vsr_can_frame *in, struct canfd_frame *out);

/* Microseconds of a clock (CLOCK_MONOTONIC / CLOCK_REALTIME). */
uint64_t vsr_now_us(int clock_id);

#endif
