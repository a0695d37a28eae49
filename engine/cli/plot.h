/* Time-series plots as SVG, in the layout of the thesis's figures: the head's descent,
 * rotation, flexion and lateral bending over time in one panel, the expulsion force beneath. */
#ifndef PARTUS_CLI_PLOT_H
#define PARTUS_CLI_PLOT_H

#include <stddef.h>

typedef struct {
    size_t n, cap;
    double *t, *descent_cm, *rotation_deg, *flexion_deg, *lateral_deg, *force_n;
} plot_series;

/* Appends one sample; returns -1 when out of memory. */
int plot_append(plot_series *s, double t, double descent_cm, double rotation_deg, double flexion_deg,
                double lateral_deg, double force_n);
void plot_free(plot_series *s);

/* Writes the SVG; event times (s, -1 = none) are marked on the time axis with their names.
 * Returns 0, or -1 when the file cannot be written. */
int plot_write_svg(const char *path, const char *title, const plot_series *s, const double *event_t,
                   const char *const *event_name, int nevent);

/* A round step (1, 2 or 5 times a power of ten) for about n ticks over span. */
double plot_tick_step(double span, int n);

#endif
