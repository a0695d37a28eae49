/* The plot of a sweep's search: the smallest value found per case (the minimum expulsion force
 * that delivers the head, say) against the sweep's first key, one line per combination of the
 * other keys; a case that did not reach the event within the bracket is a cross at its top. */
#include "sweep.h"
#include "plot.h"
#include "partus/labour.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_GROUPS 12

typedef struct {
    double x, y; /* y NAN: not reached */
    int group;
} point;

static int by_x(const void *a, const void *b)
{
    const point *p = a, *q = b;
    return (p->x > q->x) - (p->x < q->x);
}

/* "key=value, ..." of every key but the first. */
static void group_label(const sweep *s, json_t *params, char *out, size_t n)
{
    out[0] = 0;
    for (int k = 1; k < s->nkeys; k++) {
        size_t used = strlen(out);
        snprintf(out + used, n - used, "%s%s = %g", k > 1 ? ", " : "", s->key[k],
                 json_number_value(json_object_get(params, s->key[k])));
    }
}

int sweep_plot_search(const char *path, const sweep *s, json_t *results)
{
    size_t n = json_array_size(results);
    point *pt = calloc(n ? n : 1, sizeof *pt);
    char label[MAX_GROUPS][512];
    int ngroup = 0;
    if (!pt) return -1;
    double x0 = INFINITY, x1 = -INFINITY;
    for (size_t i = 0; i < n; i++) {
        json_t *r = json_array_get(results, i), *params = json_object_get(r, "params");
        json_t *min = json_object_get(json_object_get(r, "search"), "min");
        pt[i].x = s->nkeys > 0 ? json_number_value(json_object_get(params, s->key[0]))
                               : (double)json_integer_value(json_object_get(r, "index"));
        pt[i].y = json_is_number(min) ? json_number_value(min) : NAN;
        char l[512];
        group_label(s, params, l, sizeof l);
        int g = 0;
        while (g < ngroup && strcmp(label[g], l) != 0) g++;
        if (g == ngroup && ngroup < MAX_GROUPS) snprintf(label[ngroup++], sizeof label[0], "%s", l);
        pt[i].group = g < ngroup ? g : ngroup - 1; /* past MAX_GROUPS the last line takes the rest */
        x0 = fmin(x0, pt[i].x);
        x1 = fmax(x1, pt[i].x);
    }
    qsort(pt, n, sizeof *pt, by_x);
    if (!(x1 > x0)) {
        x0 -= 1;
        x1 += 1;
    }
    const double L = 80, T = 40, W = 560, H = 320;
    double pad = 0.05 * (x1 - x0), lo = s->search.from, hi = s->search.to;
    x0 -= pad;
    x1 += pad;
    FILE *f = fopen(path, "w");
    if (!f) {
        free(pt);
        return -1;
    }
#define PX(x) (L + W * ((x) - x0) / (x1 - x0))
#define PY(y) (T + H * (1 - ((y) - lo) / (hi - lo)))
    fprintf(f, "<svg xmlns='http://www.w3.org/2000/svg' width='900' height='420' font-family='sans-serif'>\n"
               "<rect width='100%%' height='100%%' fill='white'/>\n"
               "<text x='%g' y='22' text-anchor='middle' font-size='14'>smallest %s for which \"%s\" happens</text>\n"
               "<rect x='%g' y='%g' width='%g' height='%g' fill='none' stroke='#444'/>\n",
            L + W / 2, s->search.param, pt_event_name(s->search.event), L, T, W, H);
    double step = plot_tick_step(hi - lo, 6);
    for (double y = ceil(lo / step) * step; y <= hi + 1e-9 * step; y += step) {
        fprintf(f, "<line x1='%g' x2='%g' y1='%.1f' y2='%.1f' stroke='#ddd'/><text x='%g' y='%.1f' text-anchor='end' "
                   "font-size='11'>%g</text>\n", L, L + W, PY(y), PY(y), L - 4, PY(y) + 4, y);
    }
    for (size_t i = 0; i < n; i++)
        if (i == 0 || pt[i].x != pt[i - 1].x)
            fprintf(f, "<text x='%.1f' y='%g' text-anchor='middle' font-size='11'>%g</text>\n", PX(pt[i].x), T + H + 14,
                    pt[i].x);
    fprintf(f, "<text x='%g' y='%g' text-anchor='middle' font-size='12'>%s</text>\n", L + W / 2, T + H + 32,
            s->nkeys > 0 ? s->key[0] : "case");
    static const char *colour[] = {"#1f5fbf", "#d62728", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b"};
    for (int g = 0; g < ngroup; g++) {
        const char *c = colour[g % 6];
        fprintf(f, "<polyline fill='none' stroke='%s' stroke-width='1.5' points='", c);
        for (size_t i = 0; i < n; i++)
            if (pt[i].group == g && !isnan(pt[i].y)) fprintf(f, "%.1f,%.1f ", PX(pt[i].x), PY(pt[i].y));
        fprintf(f, "'/>\n");
        for (size_t i = 0; i < n; i++) {
            if (pt[i].group != g) continue;
            if (isnan(pt[i].y))
                fprintf(f, "<path d='M%.1f %.1fl8 8m0 -8l-8 8' stroke='%s' stroke-width='2'/>\n", PX(pt[i].x) - 4,
                        PY(hi) - 4, c);
            else fprintf(f, "<circle cx='%.1f' cy='%.1f' r='3' fill='%s'/>\n", PX(pt[i].x), PY(pt[i].y), c);
        }
        fprintf(f, "<line x1='%g' x2='%g' y1='%d' y2='%d' stroke='%s' stroke-width='2'/><text x='%g' y='%d' "
                   "font-size='11'>%s</text>\n", L + W + 16, L + W + 36, 50 + 18 * g, 50 + 18 * g, c, L + W + 42,
                54 + 18 * g, label[g][0] ? label[g] : "all cases");
    }
    fprintf(f, "<text x='%g' y='%d' font-size='11'>x: not reached up to %g</text>\n", L + W + 16, 54 + 18 * ngroup,
            hi);
    fprintf(f, "</svg>\n");
#undef PX
#undef PY
    free(pt);
    return fclose(f) == 0 ? 0 : -1;
}
