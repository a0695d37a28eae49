/* A small test harness. Each suite is one program; each case prints one line,
 * "PASS suite/case" or "FAIL suite/case", which tests/run.sh counts.
 * Assertions print both values so a failure says what was measured. */
#ifndef PARTUS_CHECK_H
#define PARTUS_CHECK_H

#include <stdio.h>

typedef struct {
    const char *name;
    void (*fn)(void);
} check_case;

/* Runs every case (or only those named on the command line); returns the exit status. */
int check_run(const char *suite, const check_case *cases, int ncases, int argc, char **argv);

/* Records a failure of the running case; used by the macros below. */
void check_fail(const char *file, int line, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Number of failures recorded in the running case so far. */
int check_failures(void);

#define CHECK(cond) \
    do { if (!(cond)) check_fail(__FILE__, __LINE__, "%s", #cond); } while (0)

#define CHECK_MSG(cond, ...) \
    do { if (!(cond)) check_fail(__FILE__, __LINE__, __VA_ARGS__); } while (0)

#define CHECK_EQ_INT(a, b) \
    do { long long a_ = (long long)(a), b_ = (long long)(b); \
         if (a_ != b_) check_fail(__FILE__, __LINE__, "%s = %lld, expected %s = %lld", #a, a_, #b, b_); \
    } while (0)

/* |a - b| <= tol */
#define CHECK_NEAR(a, b, tol) \
    do { double a_ = (a), b_ = (b), t_ = (tol); \
         if (!(a_ - b_ <= t_ && b_ - a_ <= t_)) \
             check_fail(__FILE__, __LINE__, "%s = %.10g, expected %s = %.10g within %.3g", \
                        #a, a_, #b, b_, t_); \
    } while (0)

/* |a - b| <= rel * |b| */
#define CHECK_REL(a, b, rel) \
    do { double a_ = (a), b_ = (b), r_ = (rel); double d_ = a_ - b_; if (d_ < 0) d_ = -d_; \
         double m_ = b_ < 0 ? -b_ : b_; \
         if (!(d_ <= r_ * m_)) \
             check_fail(__FILE__, __LINE__, "%s = %.10g, expected %s = %.10g within %.3g%%", \
                        #a, a_, #b, b_, 100.0 * r_); \
    } while (0)

#define CHECK_MAIN(suite, ...) \
    int main(int argc, char **argv) { \
        static const check_case cases_[] = { __VA_ARGS__ }; \
        return check_run(suite, cases_, (int)(sizeof cases_ / sizeof cases_[0]), argc, argv); \
    }

#define CASE(fn) { #fn, fn }

#endif
