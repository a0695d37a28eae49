/* Springs in series and the logarithmic regression against the thesis's printed values
 * (Tables 3.1-3.3, 3.11-3.13 and section 3.2.2.5), from assets/data/cervical-segments.json. */
#include "check.h"
#include "partus/stiffness.h"

#include <jansson.h>
#include <math.h>
#include <string.h>

static const char *columns[] = {"flexion", "extension", "compression", "tension", "lateral_bending", "axial_rotation"};

static json_t *load(void)
{
    json_error_t e;
    json_t *j = json_load_file("assets/data/cervical-segments.json", 0, &e);
    CHECK_MSG(j != NULL, "cannot read cervical-segments.json: %s", e.text);
    return j;
}

static double round_to(double v, int decimals)
{
    double s = pow(10.0, decimals);
    return round(v * s) / s;
}

static void series_of_two_equal_springs_is_half(void)
{
    double k[2] = {0.3130, 0.3130};
    CHECK_NEAR(ptu_series_stiffness(k, 2), 0.1565, 1e-15);
    double z[3] = {1, 0, 2};
    CHECK_NEAR(ptu_series_stiffness(z, 3), 0, 0);
    CHECK_NEAR(ptu_series_stiffness(k, 0), 0, 0);
}

static void combined_rows_of_tables_3_11_to_3_13(void)
{
    json_t *j = load();
    if (!j) return;
    json_t *segs = json_object_get(j, "segments");
    const char *key;
    json_t *g;
    int checked = 0;
    json_object_foreach(json_object_get(j, "groups"), key, g) {
        if (!json_is_object(g)) continue;
        json_t *names = json_object_get(g, "segments");
        for (size_t c = 0; c < 6; c++) {
            double k[8];
            int n = 0;
            size_t i;
            json_t *name;
            json_array_foreach(names, i, name)
                k[n++] = json_number_value(json_object_get(json_object_get(segs, json_string_value(name)), columns[c]));
            double printed = json_number_value(json_object_get(json_object_get(g, "printed"), columns[c]));
            int dec = (int)json_integer_value(json_object_get(json_object_get(g, "decimals"), columns[c]));
            double combined = ptu_series_stiffness(k, n);
            CHECK_MSG(round_to(combined, dec) == round_to(printed, dec),
                      "Table %s %s: springs in series give %.*f, printed %.*f",
                      json_string_value(json_object_get(g, "table")), columns[c], dec + 2, combined, dec, printed);
            checked++;
        }
    }
    CHECK_EQ_INT(checked, 18);
    json_decref(j);
}

/* Mean over the rows that have a value in the column. */
static double column_mean(json_t *rows, int col, int *count)
{
    double sum = 0;
    *count = 0;
    size_t i;
    json_t *r;
    json_array_foreach(rows, i, r) {
        json_t *v = json_array_get(r, (size_t)col + 1);
        if (json_is_number(v)) {
            sum += json_number_value(v);
            (*count)++;
        }
    }
    return sum / *count;
}

static void segment_means_of_tables_3_2_and_3_3(void)
{
    json_t *j = load();
    if (!j) return;
    json_t *nb = json_object_get(j, "newborn_tables"), *segs = json_object_get(j, "segments");
    static const char *pairs[][2] = {{"C4-C5", "C4-C5"}, {"C6-C7", "C6-C7"}};
    for (int p = 0; p < 2; p++)
        for (int c = 0; c < 6; c++) {
            int n;
            double mean = column_mean(json_object_get(nb, pairs[p][0]), c, &n);
            double printed = json_number_value(json_object_get(json_object_get(segs, pairs[p][1]), columns[c]));
            int dec = c == 2 || c == 3 ? 1 : 4;
            CHECK_MSG(round_to(mean, dec) == round_to(printed, dec), "%s %s: mean of %d rows %.6f, Table 3.13 %.4f",
                      pairs[p][0], columns[c], n, mean, printed);
        }
    /* C1-C2 (Table 3.1): flexion, compression and tension are the means over the five
       specimens with values, as printed for O-C2 in Table 3.12 */
    int cols[] = {0, 2, 3};
    for (int i = 0; i < 3; i++) {
        int n;
        double mean = column_mean(json_object_get(nb, "C1-C2"), cols[i], &n);
        double printed = json_number_value(json_object_get(json_object_get(segs, "O-C2"), columns[cols[i]]));
        CHECK_EQ_INT(n, 5);
        CHECK_NEAR(mean, printed, 5e-5 * printed);
    }
    json_decref(j);
}

static void logarithmic_regression_of_c1_c2_axial_rotation(void)
{
    json_t *j = load();
    if (!j) return;
    json_t *nk = json_object_get(j, "nuckley_c1c2_axial");
    json_t *ids = json_object_get(nk, "specimens"), *ages = json_object_get(nk, "age_years"),
           *ks = json_object_get(nk, "axial_rotation_nm_per_rad"), *ex = json_object_get(nk, "fit_excludes");
    double x[16], y[16];
    int n = 0;
    for (size_t i = 0; i < json_array_size(ids); i++) {
        int skip = 0;
        for (size_t e = 0; e < json_array_size(ex); e++)
            if (strcmp(json_string_value(json_array_get(ids, i)), json_string_value(json_array_get(ex, e))) == 0) skip = 1;
        if (skip) continue;
        x[n] = 12.0 * json_number_value(json_array_get(ages, i));           /* age in months */
        y[n] = json_number_value(json_array_get(ks, i)) / 57.29578;         /* eq. 3.1 */
        n++;
    }
    double a, b;
    CHECK_EQ_INT(ptu_log_regression(x, y, n, &a, &b), 0);
    CHECK_MSG(round_to(a, 4) == 0.0471 && round_to(b, 4) == 0.1776, "fit y = %.5f ln(x) + %.5f; printed 0.0471, 0.1776", a, b);
    /* the day-1 value is the intercept, and Table 3.1's newborn predictions follow from it */
    CHECK_NEAR(round_to(0.0471 * log(1.0) + 0.1776, 4), 0.1776, 1e-12);
    const double months[] = {0.03, 0.37, 0.53, 0.8}, table[] = {0.179, 0.192, 0.198, 0.205};
    for (int i = 0; i < 4; i++) CHECK_NEAR(round_to(0.0471 * log(months[i] + 1.0) + 0.1776, 3), table[i], 1e-12);
    double one = 1, two = 2;
    CHECK_EQ_INT(ptu_log_regression(&one, &two, 1, &a, &b), -1);
    json_decref(j);
}

CHECK_MAIN("stiffness", CASE(series_of_two_equal_springs_is_half), CASE(combined_rows_of_tables_3_11_to_3_13),
           CASE(segment_means_of_tables_3_2_and_3_3), CASE(logarithmic_regression_of_c1_c2_axial_rotation))
