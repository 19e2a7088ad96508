/* SocketCAN raw sockets (see canio.h). */
#define _GNU_SOURCE
#include <errno.h>
#include <net/if.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include "canio.h"

int vsr_canio_open(vsr_canio *c, const char *iface, int fd_frames, int rx, int rcvbuf, char *err, size_t errlen)
{
    memset(c, 0, sizeof *c);
    c->fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (c->fd < 0) { snprintf(err, errlen, "socket(PF_CAN): %s", strerror(errno)); return -1; }
    struct ifreq ifr;
    memset(&ifr, 0, sizeof ifr);
    snprintf(ifr.ifr_name, sizeof ifr.ifr_name, "%s", iface);
    if (ioctl(c->fd, SIOCGIFINDEX, &ifr) < 0) {
        snprintf(err, errlen, "interface %s: %s", iface, strerror(errno));
        goto fail;
    }
    if (fd_frames) {
        int on = 1;
        if (setsockopt(c->fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) {
            snprintf(err, errlen, "CAN_RAW_FD_FRAMES: %s", strerror(errno));
            goto fail;
        }
        c->fd_frames = 1;
    }
    if (!rx) {
        if (setsockopt(c->fd, SOL_CAN_RAW, CAN_RAW_FILTER, NULL, 0) < 0) {
            snprintf(err, errlen, "CAN_RAW_FILTER: %s", strerror(errno));
            goto fail;
        }
    } else {
        if (rcvbuf > 0 && setsockopt(c->fd, SOL_SOCKET, SO_RCVBUFFORCE, &rcvbuf, sizeof rcvbuf) < 0)
            setsockopt(c->fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf, sizeof rcvbuf); /* capped by rmem_max */
        /* error frames too: the node counts them (and must survive them) */
        can_err_mask_t err_mask = CAN_ERR_MASK;
        setsockopt(c->fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask);
        int on = 1;
        if (setsockopt(c->fd, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof on) < 0 ||
            setsockopt(c->fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on) < 0) {
            snprintf(err, errlen, "SO_RXQ_OVFL/SO_TIMESTAMP: %s", strerror(errno));
            goto fail;
        }
        socklen_t len = sizeof c->rcvbuf;
        getsockopt(c->fd, SOL_SOCKET, SO_RCVBUF, &c->rcvbuf, &len);
    }
    struct sockaddr_can addr;
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(c->fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        snprintf(err, errlen, "bind %s: %s", iface, strerror(errno));
        goto fail;
    }
    return 0;
fail:
    close(c->fd);
    c->fd = -1;
    return -1;
}

void vsr_canio_close(vsr_canio *c)
{
    if (c->fd >= 0) close(c->fd);
    c->fd = -1;
}

int vsr_canio_send(vsr_canio *c, const struct canfd_frame *f, int fd, int timeout_ms, uint64_t *retries)
{
    size_t size = fd ? CANFD_MTU : CAN_MTU;
    uint64_t t0 = 0;
    for (;;) {
        ssize_t n = write(c->fd, f, size);
        if (n == (ssize_t)size) return 0;
        if (n >= 0) { errno = EIO; return -1; }
        if (errno == EINTR) continue;
        if (errno != ENOBUFS && errno != EAGAIN) return -1;
        /* the device queue is full: wait for room (poll, then a short sleep,
         * since ENOBUFS does not always wake POLLOUT) and retry */
        if (!t0) t0 = vsr_now_us(CLOCK_MONOTONIC);
        else if (vsr_now_us(CLOCK_MONOTONIC) - t0 > (uint64_t)timeout_ms * 1000u) return -1;
        (*retries)++;
        struct pollfd p = { .fd = c->fd, .events = POLLOUT };
        poll(&p, 1, 1);
        struct timespec ts = { 0, 20000 };
        nanosleep(&ts, NULL);
    }
}

size_t vsr_canio_send_batch(vsr_canio *c, const struct canfd_frame *f, const uint8_t *fd, size_t n,
                            int timeout_ms, uint64_t *retries, uint64_t *syscalls)
{
    enum { MAXB = 8192 };            /* one call for any batch the simulator makes */
    static struct mmsghdr msg[MAXB];
    static struct iovec iov[MAXB];
    size_t done = 0;
    uint64_t t0 = 0;
    while (done < n) {
        size_t m = n - done < MAXB ? n - done : MAXB;
        for (size_t i = 0; i < m; i++) {
            iov[i].iov_base = (void *)&f[done + i];
            iov[i].iov_len = fd[done + i] ? CANFD_MTU : CAN_MTU;
            memset(&msg[i], 0, sizeof msg[i]);
            msg[i].msg_hdr.msg_iov = &iov[i];
            msg[i].msg_hdr.msg_iovlen = 1;
        }
        (*syscalls)++;
        int k = sendmmsg(c->fd, msg, (unsigned)m, 0);
        if (k > 0) { done += (size_t)k; t0 = 0; continue; }
        if (k < 0 && errno == EINTR) continue;
        if (k < 0 && errno != ENOBUFS && errno != EAGAIN) return done;
        if (!t0) t0 = vsr_now_us(CLOCK_MONOTONIC);
        else if (vsr_now_us(CLOCK_MONOTONIC) - t0 > (uint64_t)timeout_ms * 1000u) return done;
        (*retries)++;
        struct pollfd p = { .fd = c->fd, .events = POLLOUT };
        poll(&p, 1, 1);
        struct timespec ts = { 0, 20000 };
        nanosleep(&ts, NULL);
    }
    return done;
}

void vsr_canio_to_portable(const struct canfd_frame *in, size_t nbytes, vsr_can_frame *out)
{
    memset(out, 0, sizeof *out);
    canid_t id = in->can_id;
    out->flags = 0;
    if (id & CAN_RTR_FLAG) out->flags |= VSR_CAN_FLAG_RTR;
    if (id & CAN_ERR_FLAG) { out->flags |= VSR_CAN_FLAG_ERR; out->id = id & CAN_ERR_MASK; }  /* error class */
    else if (id & CAN_EFF_FLAG) { out->flags |= VSR_CAN_FLAG_EFF; out->id = id & CAN_EFF_MASK; }
    else out->id = id & CAN_SFF_MASK;
    size_t cap = CAN_MAX_DLEN;
    if (nbytes == CANFD_MTU) {
        out->flags |= VSR_CAN_FLAG_FD;
        if (in->flags & CANFD_BRS) out->flags |= VSR_CAN_FLAG_BRS;
        cap = CANFD_MAX_DLEN;
    }
    size_t len = in->len < cap ? in->len : cap;
    out->len = (uint8_t)len;
    memcpy(out->data, in->data, len);
}

int vsr_canio_from_portable(const vsr_can_frame *in, struct canfd_frame *out)
{
    memset(out, 0, sizeof *out);
    int fd = (in->flags & VSR_CAN_FLAG_FD) != 0;
    if (in->flags & VSR_CAN_FLAG_ERR) out->can_id = (in->id & CAN_ERR_MASK) | CAN_ERR_FLAG;
    else if (in->flags & VSR_CAN_FLAG_EFF) out->can_id = (in->id & CAN_EFF_MASK) | CAN_EFF_FLAG;
    else out->can_id = in->id & CAN_SFF_MASK;
    if (in->flags & VSR_CAN_FLAG_RTR) out->can_id |= CAN_RTR_FLAG;
    size_t cap = fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
    out->len = (uint8_t)(in->len < cap ? in->len : cap);
    if (fd && (in->flags & VSR_CAN_FLAG_BRS)) out->flags |= CANFD_BRS;
    memcpy(out->data, in->data, out->len);
    return fd;
}

uint64_t vsr_now_us(int clock_id)
{
    struct timespec ts;
    clock_gettime(clock_id, &ts);
    return (uint64_t)ts.tv_sec * 1000000u + (uint64_t)ts.tv_nsec / 1000u;
}
