/* versor-record: lcm-logger's job (every channel into an LCM event log, the
 * format lcm-logplayer and lcm.EventLog read) without its one limit that
 * matters on a slow machine: lcm-logger keeps LCM's default subscription
 * queue of 30 messages, so a recorder starved of CPU for a few tens of
 * milliseconds drops messages. Here the queue is unbounded; on SIGINT or
 * SIGTERM it handles what is still queued, closes the log and reports
 * counts on stdout as key=value lines.
 *
 *   versor-record [--lcm URL] FILE
 */
#include <lcm/eventlog.h>
#include <lcm/lcm.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/time.h>

static volatile sig_atomic_t stop;
static void on_signal(int sig) { (void)sig; stop = 1; }

typedef struct { lcm_eventlog_t *log; long long events, bytes, write_errors; } recorder;

static long long now_us(void)
{
    struct timeval tv;
    gettimeofday(&tv, NULL);
    return (long long)tv.tv_sec * 1000000LL + tv.tv_usec;
}

static void on_message(const lcm_recv_buf_t *rbuf, const char *channel, void *user)
{
    recorder *r = user;
    lcm_eventlog_event_t ev;
    memset(&ev, 0, sizeof ev);
    ev.timestamp = rbuf->recv_utime;
    ev.channellen = (int32_t)strlen(channel);
    ev.channel = (char *)channel;
    ev.datalen = (int32_t)rbuf->data_size;
    ev.data = rbuf->data;
    if (lcm_eventlog_write_event(r->log, &ev) != 0) r->write_errors++;
    r->events++;
    r->bytes += rbuf->data_size;
}

int main(int argc, char **argv)
{
    const char *url = NULL, *path = NULL;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--lcm") && i + 1 < argc) url = argv[++i];
        else if (!strcmp(argv[i], "-h") || !strcmp(argv[i], "--help")) {
            printf("usage: versor-record [--lcm URL] FILE\n"
                   "Records every LCM channel into FILE (LCM event log) until SIGINT/SIGTERM,\n"
                   "with an unbounded subscription queue; prints record.* counts at exit.\n");
            return 0;
        } else path = argv[i];
    }
    if (!path) { fprintf(stderr, "versor-record: no output FILE (see --help)\n"); return 2; }
    lcm_t *lcm = lcm_create(url);
    if (!lcm) {
        fprintf(stderr, "versor-record: lcm_create(%s) failed (no multicast route? see tools/README.md)\n",
                url ? url : "default");
        return 1;
    }
    recorder r = { lcm_eventlog_create(path, "w"), 0, 0, 0 };
    if (!r.log) { fprintf(stderr, "versor-record: cannot write %s\n", path); return 1; }
    lcm_subscription_t *sub = lcm_subscribe(lcm, ".*", on_message, &r);
    lcm_subscription_set_queue_capacity(sub, 0);   /* 0: no limit */
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    long long t0 = now_us();
    while (!stop) lcm_handle_timeout(lcm, 100);
    while (lcm_handle_timeout(lcm, 200) > 0) {}   /* what is still queued */
    lcm_eventlog_destroy(r.log);
    lcm_unsubscribe(lcm, sub);
    lcm_destroy(lcm);
    printf("record.file=%s\nrecord.events=%lld\nrecord.bytes=%lld\nrecord.write_errors=%lld\nrecord.seconds=%.3f\n",
           path, r.events, r.bytes, r.write_errors, (double)(now_us() - t0) / 1e6);
    return r.write_errors ? 1 : 0;
}
