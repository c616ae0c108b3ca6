/*
 * axisymkins: LinuxCNC 2.9 kinematics of a 3-DOF axis-symmetric parallel
 * manipulator with parasitic yaw (SCARA-Tau, Symmetric SCARA, 4/1/1), a thin
 * shim over axisym's C ABI (axisym.h, linked statically).
 *
 *   loadrt axisymkins robot=/path/to/robot.toml [units=mm|m|inch]
 *
 * Joints 0-2 are the arm angles q1-q3 in degrees (the robot file's arm
 * order); the world X, Y, Z are the TCP in machine units (`units`, default
 * mm; the robot file is in metres); the world C reports the platform's
 * parasitic yaw in degrees (it is not commanded: the inverse ignores C).
 * `robot` may also name a built-in preset (e.g. robot=tau-triangular).
 *
 * kinematicsInverse is a cold solve on home's branch every call (no state);
 * kinematicsForward seeds from the world pose it is given (its previous
 * result), as genhexkins does. Both return -1 and leave their outputs
 * untouched when there is no solution; neither allocates.
 *
 * uspace (Preempt-RT or simulation) only: the robot file is read with stdio
 * at load time, in rtapi_app_main.
 */
#include "rtapi.h"
#include "rtapi_app.h"
#include "hal.h"
#include "kinematics.h"

#include "axisym.h"

#ifdef __KERNEL__
#error "axisymkins reads its robot file with stdio at load time: build it for uspace"
#endif

#include <errno.h>
#include <stdio.h>
#include <string.h>

MODULE_AUTHOR("axisym");
MODULE_DESCRIPTION("Kinematics of axis-symmetric parallel manipulators with parasitic yaw (axisym)");
MODULE_LICENSE("Dual MIT/GPL");

static char *robot = "";
RTAPI_MP_STRING(robot, "robot file (TOML, metres and radians) or the name of a built-in preset");
static char *units = "mm";
RTAPI_MP_STRING(units, "machine units of world X, Y, Z: mm (default), m or inch");

static const double PI = 3.14159265358979323846;
static axisym_manipulator *manipulator;
static double per_metre = 1000.0; /* machine units per metre */
static int comp_id;

struct pins {
    hal_s32_t *inverse_status; /* last axisym status of the inverse (0 ok) */
    hal_s32_t *forward_status; /* last axisym status of the forward (0 ok) */
};
static struct pins *pins;

static double deg(double rad) { return rad * (180.0 / PI); }
static double rad(double deg) { return deg * (PI / 180.0); }

int kinematicsInverse(const EmcPose *world, double *joint,
                      const KINEMATICS_INVERSE_FLAGS *iflags, KINEMATICS_FORWARD_FLAGS *fflags) {
    double tcp[3], q[3], phi;
    int status;
    (void)iflags;
    if (!manipulator || !world || !joint) return -1;
    tcp[0] = world->tran.x / per_metre;
    tcp[1] = world->tran.y / per_metre;
    tcp[2] = world->tran.z / per_metre;
    status = axisym_ik(manipulator, tcp, NULL, q, &phi);
    if (pins) *pins->inverse_status = status;
    if (status != AXISYM_OK) return -1;
    joint[0] = deg(q[0]);
    joint[1] = deg(q[1]);
    joint[2] = deg(q[2]);
    if (fflags) *fflags = 0;
    return 0;
}

int kinematicsForward(const double *joint, EmcPose *world,
                      const KINEMATICS_FORWARD_FLAGS *fflags, KINEMATICS_INVERSE_FLAGS *iflags) {
    double q[3], seed_q[3], seed_pose[4], yaw, tcp[3], phi;
    int status, seeded;
    (void)fflags;
    if (!manipulator || !world || !joint) return -1;
    q[0] = rad(joint[0]);
    q[1] = rad(joint[1]);
    q[2] = rad(joint[2]);
    /* The seed: the world pose given (the previous result). The library
     * follows the assembly from a configuration along the joint-space line,
     * so it needs that pose's arm angles too: the inverse of it, its yaw
     * seeded with the world C. When the given pose does not solve (e.g. all
     * zeros before the first forward), a cold solve. */
    seed_pose[0] = world->tran.x / per_metre;
    seed_pose[1] = world->tran.y / per_metre;
    seed_pose[2] = world->tran.z / per_metre;
    yaw = rad(world->c);
    seeded = axisym_ik(manipulator, seed_pose, &yaw, seed_q, &seed_pose[3]) == AXISYM_OK;
    status = axisym_fk(manipulator, q, seeded ? seed_q : NULL, seeded ? seed_pose : NULL, tcp, &phi);
    if (pins) *pins->forward_status = status;
    if (status != AXISYM_OK) return -1;
    world->tran.x = tcp[0] * per_metre;
    world->tran.y = tcp[1] * per_metre;
    world->tran.z = tcp[2] * per_metre;
    world->a = 0.0;
    world->b = 0.0;
    world->c = deg(phi);
    world->u = 0.0;
    world->v = 0.0;
    world->w = 0.0;
    if (iflags) *iflags = 0;
    return 0;
}

int kinematicsHome(EmcPose *world, double *joint,
                   KINEMATICS_FORWARD_FLAGS *fflags, KINEMATICS_INVERSE_FLAGS *iflags) {
    double q[3], tcp[3], phi;
    if (!manipulator || !world || !joint) return -1;
    if (axisym_home(manipulator, q, tcp, &phi) != AXISYM_OK) return -1;
    joint[0] = deg(q[0]);
    joint[1] = deg(q[1]);
    joint[2] = deg(q[2]);
    memset(world, 0, sizeof *world);
    world->tran.x = tcp[0] * per_metre;
    world->tran.y = tcp[1] * per_metre;
    world->tran.z = tcp[2] * per_metre;
    world->c = deg(phi);
    if (fflags) *fflags = 0;
    if (iflags) *iflags = 0;
    return 0;
}

KINEMATICS_TYPE kinematicsType(void) { return KINEMATICS_BOTH; }

/* Not switchable (KINS_NOT_SWITCHABLE, without its unused parameter). */
int kinematicsSwitchable(void) { return 0; }
int kinematicsSwitch(int switchkins_type) {
    (void)switchkins_type;
    return 0;
}

EXPORT_SYMBOL(kinematicsSwitchable);
EXPORT_SYMBOL(kinematicsSwitch);
EXPORT_SYMBOL(kinematicsType);
EXPORT_SYMBOL(kinematicsForward);
EXPORT_SYMBOL(kinematicsInverse);
EXPORT_SYMBOL(kinematicsHome);

/* Reads the robot file `path` (or makes the preset of that name). */
static int load(const char *path) {
    static char text[1 << 18];
    char error[512];
    size_t n;
    int status;
    FILE *f = fopen(path, "rb");
    if (!f) {
        status = axisym_preset(path, &manipulator);
        if (status == AXISYM_OK) return 0;
        rtapi_print_msg(RTAPI_MSG_ERR,
                        "axisymkins: robot=%s is neither a readable robot file (%s) nor a preset\n",
                        path, strerror(errno));
        return -EINVAL;
    }
    n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    if (n == sizeof text - 1) {
        rtapi_print_msg(RTAPI_MSG_ERR, "axisymkins: robot file %s is too large\n", path);
        return -EINVAL;
    }
    text[n] = '\0';
    status = axisym_from_toml(text, &manipulator, error, sizeof error);
    if (status != AXISYM_OK) {
        rtapi_print_msg(RTAPI_MSG_ERR, "axisymkins: robot file `%s`, %s\n", path, error);
        return -EINVAL;
    }
    return 0;
}

int rtapi_app_main(void) {
    int res;
    if (strcmp(units, "mm") == 0) per_metre = 1000.0;
    else if (strcmp(units, "m") == 0) per_metre = 1.0;
    else if (strcmp(units, "inch") == 0) per_metre = 1000.0 / 25.4;
    else {
        rtapi_print_msg(RTAPI_MSG_ERR, "axisymkins: units=%s: use mm, m or inch\n", units);
        return -EINVAL;
    }
    if (!robot || !*robot) {
        rtapi_print_msg(RTAPI_MSG_ERR, "axisymkins: give the robot: loadrt axisymkins robot=FILE.toml\n");
        return -EINVAL;
    }
    comp_id = hal_init("axisymkins");
    if (comp_id < 0) return comp_id;
    res = load(robot);
    if (res < 0) goto fail;
    pins = hal_malloc(sizeof *pins);
    if (!pins) {
        res = -ENOMEM;
        goto fail;
    }
    if ((res = hal_pin_s32_new("axisymkins.inverse-status", HAL_OUT, &pins->inverse_status, comp_id)) < 0 ||
        (res = hal_pin_s32_new("axisymkins.forward-status", HAL_OUT, &pins->forward_status, comp_id)) < 0)
        goto fail;
    *pins->inverse_status = 0;
    *pins->forward_status = 0;
    rtapi_print_msg(RTAPI_MSG_INFO, "axisymkins: %s, IK method %s, units %s\n", robot,
                    axisym_ik_method(manipulator), units);
    hal_ready(comp_id);
    return 0;
fail:
    pins = NULL;
    axisym_free(manipulator);
    manipulator = NULL;
    hal_exit(comp_id);
    return res;
}

void rtapi_app_exit(void) {
    axisym_manipulator *m = manipulator;
    manipulator = NULL;
    pins = NULL;
    axisym_free(m);
    hal_exit(comp_id);
}
