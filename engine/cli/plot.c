#include "plot.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>

int plot_append(plot_series *s, double t, double descent_cm, double rotation_deg, double flexion_deg,
                double lateral_deg, double force_n)
{
    if (s->n == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 1024;
        double **cols[] = {&s->t, &s->descent_cm, &s->rotation_deg, &s->flexion_deg, &s->lateral_deg, &s->force_n};
        for (size_t i = 0; i < 6; i++) {
            double *p = realloc(*cols[i], cap * sizeof(double));
            if (!p) return -1;
            *cols[i] = p;
        }
        s->cap = cap;
    }
    s->t[s->n] = t;
    s->descent_cm[s->n] = descent_cm;
    s->rotation_deg[s->n] = rotation_deg;
    s->flexion_deg[s->n] = flexion_deg;
    s->lateral_deg[s->n] = lateral_deg;
    s->force_n[s->n] = force_n;
    s->n++;
    return 0;
}

void plot_free(plot_series *s)
{
    free(s->t);
    free(s->descent_cm);
    free(s->rotation_deg);
    free(s->flexion_deg);
    free(s->lateral_deg);
    free(s->force_n);
}

typedef struct {
    double x0, y0, w, h;    /* panel in pixels */
    double t1;              /* time range [0, t1] */
    double lo, hi;          /* value range */
} panel;

static double px(const panel *p, double t) { return p->x0 + p->w * (p->t1 > 0 ? t / p->t1 : 0); }
static double py(const panel *p, double v) { return p->y0 + p->h * (1 - (v - p->lo) / (p->hi - p->lo)); }

static void range(const double *const *cols, int ncol, size_t n, double *lo, double *hi)
{
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int c = 0; c < ncol; c++)
        for (size_t i = 0; i < n; i++) {
            if (cols[c][i] < *lo) *lo = cols[c][i];
            if (cols[c][i] > *hi) *hi = cols[c][i];
        }
    if (!(*hi > *lo)) {
        *lo -= 1;
        *hi += 1;
    }
    double pad = 0.05 * (*hi - *lo);
    *lo -= pad;
    *hi += pad;
}

double plot_tick_step(double span, int n)
{
    double raw = span / n, mag = pow(10, floor(log10(raw)));
    double f = raw / mag;
    return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

static void axes(FILE *f, const panel *p, const char *ylabel)
{
    fprintf(f, "<rect x='%.1f' y='%.1f' width='%.1f' height='%.1f' fill='none' stroke='#444'/>\n", p->x0, p->y0, p->w, p->h);
    double st = plot_tick_step(p->hi - p->lo, 6);
    for (double v = ceil(p->lo / st) * st; v <= p->hi; v += st) {
        fprintf(f, "<line x1='%.1f' x2='%.1f' y1='%.1f' y2='%.1f' stroke='#ddd'/>\n", p->x0, p->x0 + p->w, py(p, v), py(p, v));
        fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='end' font-size='11'>%g</text>\n", p->x0 - 4, py(p, v) + 4, v);
    }
    double tt = plot_tick_step(p->t1 > 0 ? p->t1 : 1, 8);
    for (double t = 0; t <= p->t1 + 1e-9; t += tt)
        fprintf(f, "<text x='%.1f' y='%.1f' text-anchor='middle' font-size='11'>%g</text>\n", px(p, t), p->y0 + p->h + 14, t);
    fprintf(f, "<text x='%.1f' y='%.1f' font-size='12' transform='rotate(-90 %.1f %.1f)' text-anchor='middle'>%s</text>\n",
            p->x0 - 38, p->y0 + p->h / 2, p->x0 - 38, p->y0 + p->h / 2, ylabel);
}

static void line(FILE *f, const panel *p, const double *t, const double *v, size_t n, const char *colour)
{
    fprintf(f, "<polyline fill='none' stroke='%s' stroke-width='1.5' points='", colour);
    /* at most ~2000 points: a plot, not a data file */
    size_t stride = n > 2000 ? n / 2000 : 1;
    for (size_t i = 0; i < n; i += stride) fprintf(f, "%.1f,%.1f ", px(p, t[i]), py(p, v[i]));
    fprintf(f, "'/>\n");
}

int plot_write_svg(const char *path, const char *title, const plot_series *s, const double *event_t,
                   const char *const *event_name, int nevent)
{
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    double t1 = s->n ? s->t[s->n - 1] : 1;
    panel top = {70, 40, 820, 300, t1, 0, 0}, bottom = {70, 400, 820, 140, t1, 0, 0};
    const double *cols[] = {s->descent_cm, s->rotation_deg, s->flexion_deg, s->lateral_deg};
    range(cols, 4, s->n, &top.lo, &top.hi);
    const double *fc[] = {s->force_n};
    range(fc, 1, s->n, &bottom.lo, &bottom.hi);
    if (bottom.lo > 0) bottom.lo = 0;
    fprintf(f, "<svg xmlns='http://www.w3.org/2000/svg' width='920' height='590' font-family='sans-serif'>\n"
               "<rect width='100%%' height='100%%' fill='white'/>\n"
               "<text x='460' y='22' text-anchor='middle' font-size='15'>%s</text>\n", title);
    axes(f, &top, "cm / degrees");
    axes(f, &bottom, "expulsion force (N)");
    fprintf(f, "<text x='480' y='585' text-anchor='middle' font-size='12'>time (s)</text>\n");
    static const char *colour[] = {"#1f5fbf", "#d62728", "#ff7f0e", "#bcbd22"};
    static const char *label[] = {"descent (cm, head's lowest point)", "rotation (deg, 0 LOT, 90 OA)",
                                  "flexion (deg, + flexion)", "lateral bending (deg)"};
    for (int c = 0; c < 4; c++) {
        line(f, &top, s->t, cols[c], s->n, colour[c]);
        fprintf(f, "<line x1='%d' x2='%d' y1='%d' y2='%d' stroke='%s' stroke-width='2'/><text x='%d' y='%d' font-size='11'>%s</text>\n",
                80 + 205 * c, 100 + 205 * c, 360, 360, colour[c], 104 + 205 * c, 364, label[c]);
    }
    line(f, &bottom, s->t, s->force_n, s->n, "#d62728");
    for (int e = 0; e < nevent; e++) {
        if (event_t[e] < 0) continue;
        double x = px(&top, event_t[e]);
        fprintf(f, "<line x1='%.1f' x2='%.1f' y1='%.1f' y2='%.1f' stroke='#888' stroke-dasharray='3,3'/>\n", x, x, top.y0,
                top.y0 + top.h);
        fprintf(f, "<text x='%.1f' y='%.1f' font-size='10' transform='rotate(-90 %.1f %.1f)'>%s</text>\n", x - 2,
                top.y0 + top.h - 4, x - 2, top.y0 + top.h - 4, event_name[e]);
    }
    fprintf(f, "</svg>\n");
    return fclose(f) == 0 ? 0 : -1;
}
