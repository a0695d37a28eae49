#include "labour_fields.h"

/* Defaults after the thesis: contractions between 30 N and a peak rising to 150 N (3.3.3.3,
 * Moreau et al. 2008), reduced after the head is born (Figure 3.43). The cycle length and
 * rise time are not printed; 20 s cycles and a 120 s rise give the several-minute second
 * stage of its figures. The push runs along the expulsion axis unless the scene turns it to the
 * fetal axis as the head descends (fetal_axis_*_station_cm). */
const labour_field pt_labour_fields[PT_LABOUR_NPARAM] = {
    {"expulsion", "base_n", PT_LP_BASE, "N", 0, 1000, 30, "force between contractions"},
    {"expulsion", "peak_start_n", PT_LP_PEAK_START, "N", 0, 1000, 30, "contraction peak at the start"},
    {"expulsion", "peak_max_n", PT_LP_PEAK_MAX, "N", 0, 1000, 150, "highest contraction peak"},
    {"expulsion", "ramp_s", PT_LP_RAMP, "s", 0, 1e5, 120, "time for the peak to rise to its highest"},
    {"expulsion", "period_s", PT_LP_PERIOD, "s", 0.1, 1e4, 20, "contraction cycle"},
    {"expulsion", "duty", PT_LP_DUTY, "", 0.05, 1, 0.6, "fraction of the cycle spent contracting"},
    {"expulsion", "after_head_factor", PT_LP_AFTER_HEAD, "", 0, 2, 0.5, "force factor once the head is born"},
    {"expulsion", "override_n", PT_LP_OVERRIDE, "N", -1, 1000, -1, "manual force instead of the profile (-1: off)"},
    {"labour", "stall_s", PT_LP_STALL, "s", 1, 1e4, 60, "time without descent before an arrest is declared"},
    {"expulsion", "fetal_axis_from_station_cm", PT_LP_FETAL_FROM, "cm", -20, 100, 100,
     "station where the push starts to turn from the expulsion axis to the fetal axis (100: never)"},
    {"expulsion", "fetal_axis_to_station_cm", PT_LP_FETAL_TO, "cm", -20, 100, 100,
     "station from which the push runs along the fetal axis, trunk to head"},
};
