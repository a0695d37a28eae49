/* The JSON reports `partus run` writes beside metrics.csv. */
#ifndef PARTUS_CLI_RUN_REPORT_H
#define PARTUS_CLI_RUN_REPORT_H

#include "partus/partus.h"

/* summary.json: the run's settings, speed, state hash, tissues and final neck angles. 0 or -1. */
int run_write_summary(const char *path, const pt_model *m, const pt_data *d, const char *scenario, double wall);

/* events.json: the events in order, the arrest and the final position. 0 or -1. */
int run_write_events(const char *path, const pt_model *m, const pt_data *d);

#endif
