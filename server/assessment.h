/* Neck assessment (BirthViewH in Partus, thesis 3.2.3.11): the range of motion a session's head
 * reaches, and one CSV row per assessor with the columns of the thesis's results table. */
#ifndef PARTUSD_ASSESSMENT_H
#define PARTUSD_ASSESSMENT_H

#include "session.h"

#include <jansson.h>

/* After each step (sim thread): widens the session's range of motion with the neck's angles. */
void pd_assessment_track(pd_session *s);

/* Forgets the range of motion reached so far (reset, a new row). */
void pd_assessment_clear(pd_session *s);

/* The assessment_record op (sim thread): appends a row to record_dir/assessment-SESSION.csv
 * and returns the reply text. */
char *pd_assessment_record(pd_session *s, json_t *id, json_t *args, ptp_err *result);

#endif
