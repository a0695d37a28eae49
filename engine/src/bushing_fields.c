#include "bushing_fields.h"
#include "partus/model.h"

#define RAD_PER_DEG (3.14159265358979323846 / 180.0)
#define DEG_PER_RAD (180.0 / 3.14159265358979323846)

/* One rotational axis: stiffness in both units, dead zone, limit, damping in both units. */
#define AXIS(name, K, DEAD, MAX, C, what)                                                          \
    {"k_" name "_nm_per_deg", K, DEG_PER_RAD, "N m/deg", 0, 1e4, 1, what " stiffness"},           \
    {"k_" name "_nm_per_rad", K, 1.0, "N m/rad", 0, 1e6, 0, what " stiffness"},                   \
    {"dead_" name "_deg", DEAD, RAD_PER_DEG, "deg", 0, 180, 1, what ": angle below which the spring is inactive"}, \
    {"max_" name "_deg", MAX, RAD_PER_DEG, "deg", 0, 180, 1, what ": range limit, stiffer beyond (0 = none)"},     \
    {"c_" name "_nms_per_deg", C, DEG_PER_RAD, "N m s/deg", 0, 1e4, 1, what " damping"},           \
    {"c_" name "_nms_per_rad", C, 1.0, "N m s/rad", 0, 1e6, 0, what " damping"}

const bushing_field pt_bushing_fields[] = {
    {"k_compression_n_per_m", PT_BP_K_COMPRESSION, 1.0, "N/m", 0, 1e7, 1, "axial stiffness when shorter than rest"},
    {"k_tension_n_per_m", PT_BP_K_TENSION, 1.0, "N/m", 0, 1e7, 1, "axial stiffness when longer than rest"},
    {"k_shear_n_per_m", PT_BP_K_SHEAR, 1.0, "N/m", 0, 1e7, 1, "transverse stiffness"},
    {"c_linear_ns_per_m", PT_BP_C_LINEAR, 1.0, "N s/m", 0, 1e6, 1, "translational damping"},
    AXIS("flexion", PT_BP_K_FLEXION, PT_BP_DEAD_FLEXION, PT_BP_MAX_FLEXION, PT_BP_C_FLEXION, "flexion"),
    AXIS("extension", PT_BP_K_EXTENSION, PT_BP_DEAD_EXTENSION, PT_BP_MAX_EXTENSION, PT_BP_C_EXTENSION, "extension"),
    AXIS("lateral", PT_BP_K_LATERAL, PT_BP_DEAD_LATERAL, PT_BP_MAX_LATERAL, PT_BP_C_LATERAL, "lateral bending"),
    AXIS("axial", PT_BP_K_AXIAL, PT_BP_DEAD_AXIAL, PT_BP_MAX_AXIAL, PT_BP_C_AXIAL, "axial rotation"),
    {"limit_factor", PT_BP_LIMIT_FACTOR, 1.0, "", 1, 1e6, 1, "stiffness multiplier beyond a range limit"},
    {"k_stop_nm_per_deg", PT_BP_K_STOP, DEG_PER_RAD, "N m/deg", 0, 1e4, 1, "hard-stop base stiffness for an axis without its own"},
    {"k_stop_nm_per_rad", PT_BP_K_STOP, 1.0, "N m/rad", 0, 1e6, 0, "hard-stop base stiffness for an axis without its own"},
};
const int pt_bushing_nfields = (int)(sizeof pt_bushing_fields / sizeof pt_bushing_fields[0]);
