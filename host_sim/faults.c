/* Fault injection (see faults.h). */
#include <stdlib.h>
#include <string.h>
#include "faults.h"

int vsr_fault_cfg_parse(vsr_fault_cfg *c, const char *text)
{
    char buf[512];
    if (strlen(text) >= sizeof buf) return -1;
    strcpy(buf, text);
    for (char *save = NULL, *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(tok, '=');
        if (!eq) return -1;
        *eq = '\0';
        char *end;
        double v = strtod(eq + 1, &end);
        if (end == eq + 1 || *end != '\0' || v < 0.0) return -1;
        if (strcmp(tok, "drop") == 0) c->drop = v;
        else if (strcmp(tok, "corrupt") == 0) c->corrupt = v;
        else if (strcmp(tok, "dup") == 0) c->dup = v;
        else if (strcmp(tok, "reorder") == 0) c->reorder = v;
        else if (strcmp(tok, "burst") == 0) c->burst = (uint32_t)v;
        else if (strcmp(tok, "bursts") == 0) c->bursts = (uint32_t)v;
        else return -1;
    }
    if (c->drop > 1.0 || c->corrupt > 1.0 || c->dup > 1.0 || c->reorder > 1.0) return -1;
    if (c->drop + c->corrupt + c->dup + c->reorder > 1.0 + 1e-12) return -1;
    if (c->burst > VSR_FAULT_MAX_OUT - 64) return -1;
    return 0;
}

static int cmp_u64(const void *a, const void *b)
{
    uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
    return x < y ? -1 : x > y;
}

int vsr_faults_init(vsr_faults *f, const vsr_fault_cfg *c, uint64_t seed, uint64_t n_samples,
                    int fd_bus, const uint32_t *own_ids, size_t n_own)
{
    memset(f, 0, sizeof *f);
    f->c = *c;
    if (f->c.burst > 0 && f->c.bursts == 0) f->c.bursts = 1;
    if (f->c.burst == 0) f->c.bursts = 0;
    vsr_rng_seed(&f->rng, seed ^ 0x6661756c7473ULL);
    f->n_samples = n_samples;
    f->fd_bus = fd_bus;
    f->own_ids = own_ids;
    f->n_own = n_own;
    if (f->c.bursts > 0) {
        f->burst_at = malloc(f->c.bursts * sizeof *f->burst_at);
        if (!f->burst_at) return -1;
        for (uint32_t i = 0; i < f->c.bursts; i++)
            f->burst_at[i] = n_samples > 2 ? 1 + vsr_rng_u64(&f->rng) % (n_samples - 2) : 0;
        qsort(f->burst_at, f->c.bursts, sizeof *f->burst_at, cmp_u64);
    }
    return 0;
}

void vsr_faults_free(vsr_faults *f)
{
    free(f->burst_at);
    f->burst_at = NULL;
}

static int own_id(const vsr_faults *f, uint32_t id)
{
    for (size_t i = 0; i < f->n_own; i++)
        if (f->own_ids[i] == id) return 1;
    return 0;
}

static const uint8_t fd_lens[] = { 0, 1, 2, 3, 4, 5, 6, 7, 8, 12, 16, 20, 24, 32, 48, 64 };

static vsr_out_frame foreign_frame(vsr_faults *f)
{
    vsr_out_frame o;
    memset(&o, 0, sizeof o);
    uint32_t id;
    do id = vsr_rng_below(&f->rng, 0x800); while (own_id(f, id));
    o.f.can_id = id;
    o.fd = f->fd_bus ? (uint8_t)vsr_rng_bernoulli(&f->rng, 0.5) : 0;
    o.f.len = o.fd ? fd_lens[vsr_rng_below(&f->rng, sizeof fd_lens)] : (uint8_t)vsr_rng_below(&f->rng, 9);
    for (int i = 0; i < o.f.len; i++) o.f.data[i] = (uint8_t)vsr_rng_below(&f->rng, 256);
    o.essential = 0;
    return o;
}

size_t vsr_faults_sample(vsr_faults *f, const vsr_out_frame *in, size_t n_in, vsr_out_frame *out)
{
    size_t n = 0;
    uint64_t k = f->index++;
    f->n.samples++;
    f->n.frames_in += n_in;

    while (f->burst_next < f->c.bursts && f->burst_at[f->burst_next] == k) {
        for (uint32_t i = 0; i < f->c.burst && n < VSR_FAULT_MAX_OUT - 2 * n_in - 1; i++) {
            out[n++] = foreign_frame(f);
            f->n.burst_frames++;
        }
        f->n.bursts++;
        f->burst_next++;
    }

    /* The sample after a held (reordered) one is sent unfaulted, then the held frame. */
    int may_fault = k > 0 && k + VSR_FAULT_TAIL < f->n_samples && !f->have_held && n_in > 0;
    double u = vsr_rng_uniform(&f->rng); /* drawn for every sample: faults don't shift later draws */
    size_t pick = n_in > 0 ? vsr_rng_below(&f->rng, (uint32_t)n_in) : 0;
    uint32_t bit = vsr_rng_below(&f->rng, 8u * 64u);
    const vsr_fault_cfg *c = &f->c;
    size_t start = n;
    for (size_t i = 0; i < n_in; i++) out[n++] = in[i];

    if (may_fault) {
        if (u < c->drop) {
            n = start;
            f->n.drop_samples++;
            f->n.drop_frames += n_in;
        } else if (u < c->drop + c->corrupt) {
            vsr_out_frame *o = &out[start + pick];
            if (o->f.len > 0) {
                bit %= 8u * o->f.len;
                o->f.data[bit / 8] ^= (uint8_t)(1u << (bit % 8));
                f->n.corrupt_frames++;
                if (o->essential) f->n.corrupt_broken++;
            }
        } else if (u < c->drop + c->corrupt + c->dup) {
            for (size_t i = n; i > start + pick + 1; i--) out[i] = out[i - 1];
            out[start + pick + 1] = out[start + pick];
            n++;
            f->n.dup_frames++;
        } else if (u < c->drop + c->corrupt + c->dup + c->reorder) {
            if (n_in >= 2) {
                size_t j = start + (pick < n_in - 1 ? pick : n_in - 2);
                vsr_out_frame t = out[j];
                out[j] = out[j + 1];
                out[j + 1] = t;
                f->n.reorder_within++;
            } else {
                f->held = out[start];
                f->have_held = 1;
                n = start;
                f->n.reorder_across++;
                f->n.frames_out += n;
                return n;
            }
        }
    }
    if (f->have_held) {
        /* the frame held by sample k-1's reorder goes after this sample's frames */
        out[n++] = f->held;
        f->have_held = 0;
    }
    f->n.frames_out += n;
    return n;
}

size_t vsr_faults_flush(vsr_faults *f, vsr_out_frame *out)
{
    if (!f->have_held) return 0;
    out[0] = f->held;
    f->have_held = 0;
    f->n.frames_out++;
    return 1;
}
