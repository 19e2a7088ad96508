/* versor-sim: scenario truth -> IMU error model -> CAN encoder (the library's)
 * -> fault injector -> SocketCAN; truth and progress on LCM.
 * Usage: versor-sim --help. */
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include "versor/can_imu.h"
#include "versor/vec3.h"
#include "versor/node.h"
#include "versor/quat.h"
#include "canio.h"
#include "faults.h"
#include "imu_model.h"
#include "reference.h"
#include "scenario.h"
#include "telemetry.h"

static const char usage[] =
"usage: versor-sim --can IFACE [options]\n"
"  --can IFACE          CAN interface (vcan0)\n"
"  --scenario NAME|FILE static | constant | coning | tumble | mixed | replay, or a\n"
"                       scenario file (key = value lines, keys as these long options)\n"
"  --duration S         seconds of samples (replay: 0 = the whole file)   [10]\n"
"  --rate HZ            sample rate of synthetic scenarios                 [1000]\n"
"  --rate-change S,HZ   from S seconds on, HZ instead (seq stays consecutive: a sensor\n"
"                       whose output rate is reconfigured while it runs)\n"
"  --fast               no real-time pacing: send as fast as the socket takes\n"
"  --max-rate SPS       with --fast: at most SPS samples per wall second\n"
"  --fd                 CAN FD (one 48-byte IMU_SAMPLE_FD frame a sample: delta-angles)\n"
"                       default classic CAN (TIME, GYRO, ACCEL [+ MAG] frames: rates)\n"
"  --seed N             scenario, noise and fault seed                     [1]\n"
"  --fault SPEC         drop=P,corrupt=P,dup=P,reorder=P,burst=N[,bursts=K] (faults.h)\n"
"  --lcm URL            LCM URL (default $LCM_DEFAULT_URL or LCM's); --no-lcm: none\n"
"  --pregen             with --fast: generate every frame first, then send (measures\n"
"                       the receiver, not the generator; no truth on LCM)\n"
"  --no-reference       skip the accuracy references (ref.* lines; saves CPU)\n"
"  --info               print the scenario's first truth and size, send nothing\n"
"  --quiet              no progress on stderr\n"
"scenario: --q0 w,x,y,z  --cone-angle A --cone-freq HZ --cone-phase A\n"
"          --omega x,y,z  --tumble-rms R --tumble-fmin HZ --tumble-fmax HZ --tumble-terms N\n"
"          --replay CSV [--replay-ned] (truth quaternion already NED; default ENU as BROAD)\n"
"          --mag-div N (a MAG reading every N samples, 0 none) [10]  --time-offset-us US [0]\n"
"IMU model (--imu ideal|mems presets, then per term; SENSOR = gyro|accel|mag; SI units,\n"
"          angles in rad, or with a 'deg' suffix):\n"
"          --SENSOR-noise D (unit/sqrt(Hz))  --SENSOR-bias x,y,z  --SENSOR-bias-sigma S\n"
"          --SENSOR-bias-rw R (unit/sqrt(s))  --SENSOR-scale x,y,z  --SENSOR-scale-sigma S\n"
"          --SENSOR-misalign S (rad)  --SENSOR-lsb Q (0: the wire's)  --SENSOR-range R (0: the wire's)\n"
"Exit report on stdout: key=value lines (sim.*, fault.*, truth.*, ref.*).\n";

typedef struct {
    char iface[64];
    vsr_scn_config scn;
    char scn_name[256];
    int fast, fd, info, quiet, no_lcm, no_reference, pregen;
    double max_rate;
    uint64_t seed;
    vsr_fault_cfg fault;
    char lcm_url[512];
    int have_lcm_url;
    vsr_imu_cfg imu;
    unsigned mag_div;
    uint64_t time_offset_us;
} sim_opts;

static void die(const char *fmt, const char *a)
{
    fprintf(stderr, "versor-sim: ");
    fprintf(stderr, fmt, a);
    fprintf(stderr, "\n");
    exit(2);
}

/* A number, with an optional "deg" suffix (times pi/180). */
static int parse_num(const char *s, double *out)
{
    char *end;
    double v = strtod(s, &end);
    if (end == s) return -1;
    while (*end == ' ') end++;
    if (strncmp(end, "deg", 3) == 0) { v *= M_PI / 180.0; end += 3; }
    if (*end != '\0') return -1;
    *out = v;
    return 0;
}

static int parse_vec(const char *s, double *v, int n)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", s);
    char *save = NULL, *tok = strtok_r(buf, ",", &save);
    for (int i = 0; i < n; i++, tok = strtok_r(NULL, ",", &save))
        if (!tok || parse_num(tok, &v[i]) != 0) return -1;
    return tok ? -1 : 0;
}

static void imu_preset(vsr_imu_cfg *c, const char *name)
{
    vsr_imu_cfg_ideal(c);
    if (strcmp(name, "ideal") == 0) return;
    if (strcmp(name, "mems") != 0) die("unknown --imu preset '%s' (ideal, mems)", name);
    /* A consumer/industrial MEMS IMU (BMI088/ICM-42688 class). */
    c->gyro.noise = 0.008 * M_PI / 180.0;          /* 0.008 deg/s/sqrt(Hz) */
    c->gyro.bias_sigma = 0.1 * M_PI / 180.0;       /* 0.1 deg/s turn-on */
    c->gyro.bias_rw = 2e-5;                        /* rad/s/sqrt(s) */
    c->gyro.scale_sigma = 2e-3;                    /* 0.2 % */
    c->gyro.misalign = 1e-3;                       /* 0.06 deg */
    c->accel.noise = 1.5e-3;                       /* 150 ug/sqrt(Hz) */
    c->accel.bias_sigma = 0.05;                    /* 5 mg */
    c->accel.bias_rw = 1e-4;
    c->accel.scale_sigma = 3e-3;
    c->accel.misalign = 1e-3;
    c->mag.noise = 0.03;                           /* uT/sqrt(Hz) */
    c->mag.bias_sigma = 0.5;
}

static void apply(sim_opts *o, const char *key, const char *val, int depth);

static void load_file(sim_opts *o, const char *path, int depth)
{
    if (depth > 4) die("scenario files nest too deep at %s", path);
    FILE *f = fopen(path, "r");
    if (!f) die("cannot open scenario file %s", path);
    char line[1024];
    while (fgets(line, sizeof line, f)) {
        char *h = strchr(line, '#');
        if (h) *h = '\0';
        char *eq = strchr(line, '=');
        char *k = line;
        while (*k == ' ' || *k == '\t') k++;
        if (*k == '\0' || *k == '\n' || *k == '\r') continue;
        char *v = eq ? eq + 1 : (char *)"1";
        if (eq) { *eq = '\0'; }
        for (char *e = k + strlen(k); e > k && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\n' || e[-1] == '\r'); ) *--e = '\0';
        while (*v == ' ' || *v == '\t') v++;
        for (char *e = v + strlen(v); e > v && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\n' || e[-1] == '\r'); ) *--e = '\0';
        apply(o, k, v, depth + 1);
    }
    fclose(f);
}

static vsr_imu_sensor_cfg *sensor_of(sim_opts *o, const char *key, const char **rest)
{
    static const struct { const char *p; size_t off; } m[] = {
        { "gyro-", offsetof(vsr_imu_cfg, gyro) }, { "accel-", offsetof(vsr_imu_cfg, accel) }, { "mag-", offsetof(vsr_imu_cfg, mag) },
    };
    for (size_t i = 0; i < 3; i++)
        if (strncmp(key, m[i].p, strlen(m[i].p)) == 0) {
            *rest = key + strlen(m[i].p);
            return (vsr_imu_sensor_cfg *)((char *)&o->imu + m[i].off);
        }
    return NULL;
}

static double num(const char *key, const char *val)
{
    double v;
    if (!val || parse_num(val, &v) != 0) die("option %s needs a number", key);
    return v;
}

static void vec(const char *key, const char *val, double *v, int n)
{
    if (!val || parse_vec(val, v, n) != 0) die("option %s needs comma-separated numbers", key);
}

static void apply(sim_opts *o, const char *key, const char *val, int depth)
{
    const char *rest;
    vsr_imu_sensor_cfg *sc;
    double v[4];
    if (strcmp(key, "can") == 0) snprintf(o->iface, sizeof o->iface, "%s", val);
    else if (strcmp(key, "scenario") == 0) {
        int k = vsr_scn_kind_parse(val);
        if (k >= 0) { o->scn.kind = (vsr_scn_kind)k; snprintf(o->scn_name, sizeof o->scn_name, "%s", val); }
        else {
            load_file(o, val, depth);
            const char *base = strrchr(val, '/');   /* the file's name names the run */
            snprintf(o->scn_name, sizeof o->scn_name, "%s", base ? base + 1 : val);
            char *dot = strrchr(o->scn_name, '.');
            if (dot) *dot = '\0';
        }
    }
    else if (strcmp(key, "duration") == 0) o->scn.duration_s = num(key, val);
    else if (strcmp(key, "rate") == 0) o->scn.rate_hz = num(key, val);
    else if (strcmp(key, "rate-change") == 0) {
        vec(key, val, v, 2);
        o->scn.rate2_at_s = v[0];
        o->scn.rate2_hz = v[1];
    }
    else if (strcmp(key, "fast") == 0) o->fast = (int)num(key, val);
    else if (strcmp(key, "max-rate") == 0) o->max_rate = num(key, val);
    else if (strcmp(key, "fd") == 0) o->fd = (int)num(key, val);
    else if (strcmp(key, "info") == 0) o->info = (int)num(key, val);
    else if (strcmp(key, "quiet") == 0) o->quiet = (int)num(key, val);
    else if (strcmp(key, "no-lcm") == 0) o->no_lcm = (int)num(key, val);
    else if (strcmp(key, "no-reference") == 0) o->no_reference = (int)num(key, val);
    else if (strcmp(key, "pregen") == 0) o->pregen = (int)num(key, val);
    else if (strcmp(key, "seed") == 0) { o->seed = (uint64_t)num(key, val); o->scn.seed = o->seed; }
    else if (strcmp(key, "fault") == 0) {
        memset(&o->fault, 0, sizeof o->fault);
        if (vsr_fault_cfg_parse(&o->fault, val) != 0) die("bad --fault '%s' (drop=P,corrupt=P,dup=P,reorder=P,burst=N,bursts=K; sum of P <= 1)", val);
    }
    else if (strcmp(key, "lcm") == 0) { snprintf(o->lcm_url, sizeof o->lcm_url, "%s", val); o->have_lcm_url = 1; }
    else if (strcmp(key, "q0") == 0) { vec(key, val, v, 4); o->scn.q0 = vsr_dq_normalize(vsr_dq(v[0], v[1], v[2], v[3])); }
    else if (strcmp(key, "cone-angle") == 0) o->scn.cone_half_angle = num(key, val);
    else if (strcmp(key, "cone-freq") == 0) o->scn.cone_freq_hz = num(key, val);
    else if (strcmp(key, "cone-phase") == 0) o->scn.cone_phase = num(key, val);
    else if (strcmp(key, "omega") == 0) { vec(key, val, v, 3); o->scn.omega_const = vsr_dv(v[0], v[1], v[2]); }
    else if (strcmp(key, "tumble-rms") == 0) o->scn.tumble_rms = num(key, val);
    else if (strcmp(key, "tumble-fmin") == 0) o->scn.tumble_fmin_hz = num(key, val);
    else if (strcmp(key, "tumble-fmax") == 0) o->scn.tumble_fmax_hz = num(key, val);
    else if (strcmp(key, "tumble-terms") == 0) o->scn.tumble_terms = (int)num(key, val);
    else if (strcmp(key, "replay") == 0) { snprintf(o->scn.replay_path, sizeof o->scn.replay_path, "%s", val); o->scn.kind = VSR_SCN_REPLAY; snprintf(o->scn_name, sizeof o->scn_name, "replay"); }
    else if (strcmp(key, "replay-ned") == 0) o->scn.replay_truth_enu = !(int)num(key, val);
    else if (strcmp(key, "mag-div") == 0) o->mag_div = (unsigned)num(key, val);
    else if (strcmp(key, "time-offset-us") == 0) o->time_offset_us = (uint64_t)num(key, val);
    else if (strcmp(key, "imu") == 0) imu_preset(&o->imu, val);
    else if ((sc = sensor_of(o, key, &rest)) != NULL) {
        if (strcmp(rest, "noise") == 0) sc->noise = num(key, val);
        else if (strcmp(rest, "bias") == 0) vec(key, val, sc->bias, 3);
        else if (strcmp(rest, "bias-sigma") == 0) sc->bias_sigma = num(key, val);
        else if (strcmp(rest, "bias-rw") == 0) sc->bias_rw = num(key, val);
        else if (strcmp(rest, "scale") == 0) vec(key, val, sc->scale, 3);
        else if (strcmp(rest, "scale-sigma") == 0) sc->scale_sigma = num(key, val);
        else if (strcmp(rest, "misalign") == 0) sc->misalign = num(key, val);
        else if (strcmp(rest, "lsb") == 0) sc->lsb = num(key, val);
        else if (strcmp(rest, "range") == 0) sc->range = num(key, val);
        else die("unknown option --%s", key);
    }
    else die("unknown option --%s (see --help)", key);
}

static int is_flag(const char *key)
{
    static const char *const flags[] = { "fast", "fd", "info", "quiet", "no-lcm", "replay-ned", "no-reference", "pregen" };
    for (size_t i = 0; i < sizeof flags / sizeof flags[0]; i++)
        if (strcmp(key, flags[i]) == 0) return 1;
    return 0;
}

static volatile sig_atomic_t g_stop;
static void on_signal(int sig) { (void)sig; g_stop = 1; }

/* The wire's quantisation and range where the user left the sensor's at 0. */
static void wire_defaults(vsr_imu_cfg *c, int fd)
{
    if (fd) {
        if (c->gyro.lsb == 0.0) c->gyro.lsb = (double)VSR_CAN_DTHETA_LSB;
        if (c->accel.lsb == 0.0) c->accel.lsb = (double)VSR_CAN_DVEL_LSB;
        /* range stays a rate limit: the int32 increments hold far more than any sensor */
        if (c->gyro.range == 0.0) c->gyro.range = 32767.0 * (double)VSR_CAN_GYRO_LSB;
        if (c->accel.range == 0.0) c->accel.range = 32767.0 * (double)VSR_CAN_ACCEL_LSB;
    } else {
        if (c->gyro.lsb == 0.0) c->gyro.lsb = (double)VSR_CAN_GYRO_LSB;
        if (c->accel.lsb == 0.0) c->accel.lsb = (double)VSR_CAN_ACCEL_LSB;
        if (c->gyro.range == 0.0) c->gyro.range = 32767.0 * (double)VSR_CAN_GYRO_LSB;
        if (c->accel.range == 0.0) c->accel.range = 32767.0 * (double)VSR_CAN_ACCEL_LSB;
    }
    if (c->mag.lsb == 0.0) c->mag.lsb = (double)VSR_CAN_MAG_LSB;
    if (c->mag.range == 0.0) c->mag.range = 32767.0 * (double)VSR_CAN_MAG_LSB;
}

static void sleep_until(uint64_t deadline_ns)
{
    struct timespec ts = { (time_t)(deadline_ns / 1000000000u), (long)(deadline_ns % 1000000000u) };
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR && !g_stop) {}
}

static uint64_t now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (uint64_t)ts.tv_sec * 1000000000u + (uint64_t)ts.tv_nsec;
}

#define TX_BATCH (2 * VSR_FAULT_MAX_OUT)
#define FAST_FLUSH 64   /* --fast: frames per sendmmsg (whole samples) */
static struct canfd_frame tx[TX_BATCH];
static uint8_t tx_fd[TX_BATCH];

typedef struct {
    size_t n;
    uint64_t sent, failed, retries, calls;
} tx_queue;

/* Sends the queued frames; a frame that could not be sent within 2 s is
 * counted as failed (never silently lost). */
static void flush_tx(vsr_canio *can, tx_queue *q)
{
    size_t k = vsr_canio_send_batch(can, tx, tx_fd, q->n, 2000, &q->retries, &q->calls);
    q->sent += k;
    q->failed += q->n - k;
    q->n = 0;
}

/* One sample's frames to the bus. Real time: at its instant `due_rt` (ns),
 * in one sendmmsg. Fast: whole samples batched, paced to --max-rate when
 * given (sample index k since t_start = due_rt). A sample's frames are never
 * split over two calls (a pause between them would look like a bus fault). */
static void send_sample(const sim_opts *o, vsr_canio *can, const vsr_out_frame *out, size_t nout,
                        uint64_t k, uint64_t due_rt, tx_queue *q)
{
    if (!o->fast) sleep_until(due_rt);
    else if (o->max_rate > 0.0) {
        /* paced fast mode: sleep only when 2 ms ahead (a sleep costs, and wakes late) */
        uint64_t due = due_rt + (uint64_t)((double)k * 1e9 / o->max_rate);
        if (due > now_ns() + 2000000u) {
            flush_tx(can, q);
            sleep_until(due);
        }
    }
    if (q->n + nout > TX_BATCH) flush_tx(can, q);
    for (size_t i = 0; i < nout; i++) {
        if (q->n == TX_BATCH) flush_tx(can, q);
        tx[q->n] = out[i].f;
        tx_fd[q->n++] = out[i].fd;
    }
    if (!o->fast || q->n >= FAST_FLUSH) flush_tx(can, q);
}

static vsr_vec3 fvec(vsr_dvec3 v) { return vsr_vec3_make((float)v.x, (float)v.y, (float)v.z); }

int main(int argc, char **argv)
{
    sim_opts o;
    memset(&o, 0, sizeof o);
    vsr_scn_config_default(&o.scn);
    snprintf(o.scn_name, sizeof o.scn_name, "coning");
    o.seed = 1;
    o.mag_div = 10;
    vsr_imu_cfg_ideal(&o.imu);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) { fputs(usage, stdout); return 0; }
        if (strncmp(a, "--", 2) != 0) die("unexpected argument '%s' (see --help)", a);
        char key[128];
        const char *val = NULL, *eq = strchr(a + 2, '=');
        if (eq) { snprintf(key, sizeof key, "%.*s", (int)(eq - a - 2), a + 2); val = eq + 1; }
        else {
            snprintf(key, sizeof key, "%s", a + 2);
            if (is_flag(key)) val = "1";
            else if (i + 1 < argc) val = argv[++i];
            else die("option --%s needs a value", key);
        }
        apply(&o, key, val, 0);
    }

    char err[512];
    vsr_scn *scn = vsr_scn_open(&o.scn, err, sizeof err);
    if (!scn) die("%s", err);
    uint64_t n = vsr_scn_count(scn);
    vsr_dquat q_first;
    int has_q_first = vsr_scn_q_first(scn, &q_first);
    vsr_dquat q_init;
    int has_q_init = vsr_scn_q_init(scn, &q_init);
    if (o.info) {
        printf("scenario=%s\nkind=%s\nsamples=%llu\nrate_hz=%.6f\nfd=%d\n", o.scn_name, vsr_scn_kind_name(o.scn.kind),
               (unsigned long long)n, vsr_scn_rate(scn), o.fd);
        if (has_q_first) printf("q_first=%.17g,%.17g,%.17g,%.17g\n", q_first.w, q_first.x, q_first.y, q_first.z);
        if (has_q_init) printf("q_init=%.17g,%.17g,%.17g,%.17g\n", q_init.w, q_init.x, q_init.y, q_init.z);
        vsr_scn_close(scn);
        return 0;
    }
    if (!o.iface[0]) die("%s", "--can IFACE is required (see --help)");

    vsr_canio can;
    if (vsr_canio_open(&can, o.iface, o.fd, 0, 0, err, sizeof err) != 0) die("%s", err);
    vsr_tel *tel = NULL;
    if (!o.no_lcm) {
        tel = vsr_tel_open(o.have_lcm_url ? o.lcm_url : NULL);
        if (!tel) fprintf(stderr, "versor-sim: LCM unavailable, continuing without truth on LCM\n");
    }
    wire_defaults(&o.imu, o.fd);
    vsr_imu imu;
    vsr_imu_init(&imu, &o.imu, o.seed);
    vsr_can_ids ids = vsr_can_ids_default();
    uint32_t own[5] = { ids.classic_base, ids.classic_base + 1u, ids.classic_base + 2u, ids.classic_base + 3u, ids.fd_id };
    vsr_faults faults;
    if (vsr_faults_init(&faults, &o.fault, o.seed, n, o.fd, own, 5) != 0) die("%s", "out of memory");
    vsr_ref ref_wire, ref_ideal;
    /* The node starts at the first sample's attitude and integrates from the
     * second sample on (node.h): so does the reference. */
    vsr_ref_init(&ref_wire, q_first, o.fd);
    vsr_ref_init(&ref_ideal, q_first, o.fd);

    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    signal(SIGPIPE, SIG_IGN);

    static vsr_out_frame in[VSR_CAN_CLASSIC_MAX_FRAMES], out[VSR_FAULT_MAX_OUT];
    uint64_t truth_sent = 0, truth_failed = 0, clipped = 0, no_truth = 0;
    uint64_t samples = 0;
    tx_queue tx_state;
    memset(&tx_state, 0, sizeof tx_state);
    vsr_out_frame *pg = NULL;
    size_t pg_len = 0, pg_cap = 0;
    uint32_t *pg_cnt = o.pregen ? calloc(n ? n : 1, sizeof *pg_cnt) : NULL;
    if (o.pregen && (!o.fast || !pg_cnt)) die("%s", "--pregen needs --fast");
    uint64_t t_start = now_ns(), last_status = t_start;
    vsr_scn_sample s, last_s;
    memset(&last_s, 0, sizeof last_s);
    int have_last = 0;
    double worst_ideal_err = 0.0, worst_wire_err = 0.0;
    /* The library itself, offline: a node fed the frames as encoded (ideal
     * transport, before faults), and an integrator fed the unquantised input,
     * configured as the node (node.h: first sample is the start). */
    static vsr_node off_node;
    vsr_node_config ncfg = vsr_node_config_default(o.fd ? VSR_IMU_DELTA : VSR_IMU_RATE);
    ncfg.q0_nb = vsr_quat_make((float)q_first.w, (float)q_first.x, (float)q_first.y, (float)q_first.z);
    vsr_node_init(&off_node, &ncfg);
    vsr_att lib_ideal;
    vsr_att_init_recon(&lib_ideal, ncfg.q0_nb, ncfg.method, ncfg.recon);
    while (!g_stop && vsr_scn_next(scn, &s)) {
        vsr_imu_sample m = vsr_imu_sample_default(o.fd ? VSR_IMU_DELTA : VSR_IMU_RATE);
        unsigned cg, ca, cm = 0;
        m.time_us = o.time_offset_us + s.t_us;
        m.seq = (uint32_t)s.k;
        m.counter = (uint8_t)(s.k % (o.fd ? VSR_CAN_FD_COUNTER_MOD : VSR_CAN_COUNTER_MOD));
        if (o.fd) {
            m.dtheta_b = fvec(vsr_imu_sensor_incr(&imu.gyro, s.dtheta_b, s.dt, &cg));
            m.dvel_b = fvec(vsr_imu_sensor_incr(&imu.accel, s.dv_b, s.dt, &ca));
            m.has_temp = true;
            m.temp_c = 25.0f;
        } else {
            m.gyro_b = fvec(vsr_imu_sensor_rate(&imu.gyro, s.gyro_b, s.dt, &cg));
            m.accel_b = fvec(vsr_imu_sensor_rate(&imu.accel, s.f_b, s.dt, &ca));
        }
        if (s.has_mag && o.mag_div && s.k % o.mag_div == 0) {
            m.mag_b = fvec(vsr_imu_sensor_rate(&imu.mag, s.mag_b, s.dt * o.mag_div, &cm));
            m.has_mag = true;
        }
        m.clip = (uint16_t)(cg | ca << 3 | cm << 6);
        if (m.clip) clipped++;

        vsr_can_frame pf[VSR_CAN_CLASSIC_MAX_FRAMES];
        size_t nf;
        if (o.fd) { vsr_can_encode_fd(&ids, &m, &pf[0]); nf = 1; }
        else nf = vsr_can_encode_classic(&ids, &m, pf);
        for (size_t i = 0; i < nf; i++) {
            in[i].fd = (uint8_t)vsr_canio_from_portable(&pf[i], &in[i].f);
            in[i].essential = !(pf[i].id == ids.classic_base + 3u && !o.fd);
        }
        /* What the node will decode: the reference integrates exactly that, in double. */
        if (!o.no_reference) {
            for (size_t i = 0; i < nf; i++) {
                vsr_node_output no;
                vsr_node_push_frame(&off_node, &pf[i], s.t_us);
                while (vsr_node_pop_output(&off_node, &no)) {}
            }
            if (s.k > 0) {
                vsr_ref_add_wire(&ref_wire, &ids, pf, nf, s.dt);
                vsr_ref_add_ideal(&ref_ideal, s.gyro_b, s.dtheta_b, s.dt);
                if (o.fd) vsr_att_add_dtheta(&lib_ideal, fvec(s.dtheta_b));
                else vsr_att_add_rate(&lib_ideal, fvec(s.gyro_b), (float)s.dt);
            }
        }
        if (s.has_truth && !o.no_reference) {
            worst_wire_err = fmax(worst_wire_err, vsr_dq_angle_between(s.q_nb, vsr_ref_get(&ref_wire)));
            worst_ideal_err = fmax(worst_ideal_err, vsr_dq_angle_between(s.q_nb, vsr_ref_get(&ref_ideal)));
        }

        size_t nout = vsr_faults_sample(&faults, in, nf, out);
        if (s.k + 1 == n) nout += vsr_faults_flush(&faults, out + nout);

        if (o.pregen) {
            if (pg_len + nout > pg_cap) {
                pg_cap = 2 * (pg_len + nout) + 1024;
                pg = realloc(pg, pg_cap * sizeof *pg);
                if (!pg) die("%s", "out of memory (--pregen)");
            }
            memcpy(pg + pg_len, out, nout * sizeof *out);
            pg_len += nout;
            pg_cnt[s.k] = (uint32_t)nout;
        } else
            send_sample(&o, &can, out, nout, samples, o.fast ? t_start : t_start + s.t_us * 1000u, &tx_state);
        samples++;
        if (!s.has_truth) no_truth++;
        if (tel && s.has_truth && !o.pregen) {
            double q[4] = { s.q_nb.w, s.q_nb.x, s.q_nb.y, s.q_nb.z }, w[3] = { s.omega_b.x, s.omega_b.y, s.omega_b.z };
            if (vsr_tel_truth(tel, (int64_t)m.time_us, (int32_t)m.seq, q, w) == 0) truth_sent++;
            else truth_failed++;
        }
        uint64_t now = now_ns();
        if (now - last_status > 500000000u) {
            last_status = now;
            const vsr_fault_counts *fc = &faults.n;
            if (tel) vsr_tel_sim(tel, o.scn_name, s.t, (int64_t)tx_state.sent, (int64_t)samples,
                                 (int64_t)(fc->drop_samples + fc->corrupt_frames + fc->dup_frames + fc->reorder_within + fc->reorder_across + fc->burst_frames), 0);
            if (!o.quiet) fprintf(stderr, "\rversor-sim: %s t=%.1f s, %llu samples, %llu frames", o.scn_name, s.t,
                                  (unsigned long long)samples, (unsigned long long)tx_state.sent);
        }
        last_s = s;
        have_last = 1;
    }
    if (o.pregen) {
        t_start = now_ns();
        size_t at = 0;
        for (uint64_t k = 0; k < samples && !g_stop; k++) {
            send_sample(&o, &can, pg + at, pg_cnt[k], k, t_start, &tx_state);
            at += pg_cnt[k];
        }
        free(pg);
        free(pg_cnt);
    }
    flush_tx(&can, &tx_state);
    uint64_t frames_sent = tx_state.sent, send_failed = tx_state.failed, send_retries = tx_state.retries, send_calls = tx_state.calls;
    double wall = (double)(now_ns() - t_start) * 1e-9;
    const vsr_fault_counts *fc = &faults.n;
    uint64_t injected = fc->drop_samples + fc->corrupt_frames + fc->dup_frames + fc->reorder_within + fc->reorder_across + fc->burst_frames;
    if (tel) vsr_tel_sim(tel, o.scn_name, have_last ? last_s.t : 0.0, (int64_t)frames_sent, (int64_t)samples, (int64_t)injected, 1);
    if (!o.quiet) fprintf(stderr, "\n");

    printf("sim.scenario=%s\nsim.kind=%s\nsim.bus=%s\n", o.scn_name, vsr_scn_kind_name(o.scn.kind), o.fd ? "fd" : "classic");
    printf("sim.samples=%llu\nsim.frames_encoded=%llu\nsim.frames_sent=%llu\nsim.send_failed=%llu\nsim.send_retries=%llu\nsim.send_syscalls=%llu\n",
           (unsigned long long)samples, (unsigned long long)fc->frames_in, (unsigned long long)frames_sent,
           (unsigned long long)send_failed, (unsigned long long)send_retries, (unsigned long long)send_calls);
    printf("sim.samples_clipped=%llu\nsim.samples_without_truth=%llu\nsim.truth_published=%llu\nsim.truth_publish_failed=%llu\n",
           (unsigned long long)clipped, (unsigned long long)no_truth, (unsigned long long)truth_sent, (unsigned long long)truth_failed);
    printf("sim.wall_s=%.3f\nsim.samples_per_s=%.0f\nsim.frames_per_s=%.0f\nsim.interrupted=%d\n", wall,
           wall > 0 ? (double)samples / wall : 0.0, wall > 0 ? (double)frames_sent / wall : 0.0, (int)g_stop);
    printf("fault.drop_samples=%llu\nfault.drop_frames=%llu\nfault.corrupt_frames=%llu\nfault.corrupt_broken=%llu\n"
           "fault.dup_frames=%llu\nfault.reorder_within=%llu\nfault.reorder_across=%llu\nfault.bursts=%llu\n"
           "fault.burst_frames=%llu\nfault.frames_out=%llu\nfault.total=%llu\n",
           (unsigned long long)fc->drop_samples, (unsigned long long)fc->drop_frames, (unsigned long long)fc->corrupt_frames,
           (unsigned long long)fc->corrupt_broken, (unsigned long long)fc->dup_frames, (unsigned long long)fc->reorder_within,
           (unsigned long long)fc->reorder_across, (unsigned long long)fc->bursts, (unsigned long long)fc->burst_frames,
           (unsigned long long)fc->frames_out, (unsigned long long)injected);
    if (have_last) {
        printf("truth.last_seq=%llu\ntruth.last_time_us=%llu\ntruth.has_last=%d\n", (unsigned long long)last_s.k,
               (unsigned long long)(o.time_offset_us + last_s.t_us), last_s.has_truth);
        if (last_s.has_truth)
            printf("truth.q_last=%.17g,%.17g,%.17g,%.17g\n", last_s.q_nb.w, last_s.q_nb.x, last_s.q_nb.y, last_s.q_nb.z);
        if (has_q_first) printf("truth.q_first=%.17g,%.17g,%.17g,%.17g\n", q_first.w, q_first.x, q_first.y, q_first.z);
        vsr_dquat qw = vsr_ref_get(&ref_wire), qi = vsr_ref_get(&ref_ideal);
        vsr_quat fo = vsr_node_attitude(&off_node), fi = vsr_att_get(&lib_ideal);
        vsr_dquat qo = vsr_dq(fo.w, fo.x, fo.y, fo.z), ql = vsr_dq(fi.w, fi.x, fi.y, fi.z);
        printf("ref.method=%s\n", vsr_ref_method_name(&ref_wire));
        printf("ref.q_wire_last=%.17g,%.17g,%.17g,%.17g\n", qw.w, qw.x, qw.y, qw.z);
        printf("ref.q_offline_node_last=%.9g,%.9g,%.9g,%.9g\n", qo.w, qo.x, qo.y, qo.z);
        if (last_s.has_truth) {
            /* error rotation vectors e, q_est = q_true Q(e): the node's error is
             * predicted as the library's on unquantised input plus the
             * quantisation effect the double reference measures */
            vsr_dvec3 e_w = vsr_dq_error_vec(last_s.q_nb, qw), e_i = vsr_dq_error_vec(last_s.q_nb, qi);
            vsr_dvec3 e_l = vsr_dq_error_vec(last_s.q_nb, ql), e_o = vsr_dq_error_vec(last_s.q_nb, qo);
            printf("ref.wire_err_last_rad=%.6g\nref.ideal_err_last_rad=%.6g\n", vsr_dv_norm(e_w), vsr_dv_norm(e_i));
            printf("ref.lib_ideal_err_last_rad=%.6g\nref.offline_node_err_last_rad=%.6g\n", vsr_dv_norm(e_l), vsr_dv_norm(e_o));
            printf("ref.quant_effect_rad=%.6g\n", vsr_dv_norm(vsr_dv_sub(e_w, e_i)));
            printf("ref.e_wire=%.9g,%.9g,%.9g\nref.e_ideal=%.9g,%.9g,%.9g\nref.e_lib_ideal=%.9g,%.9g,%.9g\n",
                   e_w.x, e_w.y, e_w.z, e_i.x, e_i.y, e_i.z, e_l.x, e_l.y, e_l.z);
        }
        printf("ref.wire_err_max_rad=%.6g\nref.ideal_err_max_rad=%.6g\n", worst_wire_err, worst_ideal_err);
    }
    fflush(stdout);
    vsr_faults_free(&faults);
    vsr_tel_close(tel);
    vsr_canio_close(&can);
    vsr_scn_close(scn);
    return send_failed ? 1 : 0;
}
