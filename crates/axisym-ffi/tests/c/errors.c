/* Every error path of the C ABI: NULL pointers, an unknown preset, robot
 * files that are not valid (the message, truncated and NUL-terminated),
 * poses without solution; outputs untouched on every failure; status names.
 * Exit 0 when every check passes; prints "N passed, N failed". */
#include "axisym.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

static int passed, failed;

#define CHECK(cond)                                                           \
    do {                                                                      \
        if (cond) {                                                           \
            passed++;                                                         \
        } else {                                                              \
            failed++;                                                         \
            fprintf(stderr, "%s:%d: check failed: %s\n", __FILE__, __LINE__, #cond); \
        }                                                                     \
    } while (0)

static int untouched3(const double *v) { return v[0] == 7.0 && v[1] == 7.0 && v[2] == 7.0; }

int main(void) {
    axisym_manipulator *m = NULL, *out = NULL;
    double tcp[3] = {1.2, 0.0, 0.0}, q[3] = {7, 7, 7}, phi = 7, x[3] = {7, 7, 7}, yaw = 7;
    double far[3] = {5.0, 0.0, 0.0}, nan3[3], inf3[3] = {0.0, 0.0, 0.0};
    double hq[3], ht[3], hphi, pose[4] = {1.0, 0.0, 0.0, 0.0};
    double all_q[AXISYM_MAX_SOLUTIONS][3], all_phi[AXISYM_MAX_SOLUTIONS];
    size_t count = 99;
    char error[256], tiny[8];
    int s;
    nan3[0] = NAN, nan3[1] = 0.0, nan3[2] = 0.0;
    inf3[0] = INFINITY;

    /* presets */
    CHECK(axisym_preset("no-such-robot", &out) == AXISYM_E_UNKNOWN_PRESET && out == NULL);
    CHECK(axisym_preset(NULL, &out) == AXISYM_E_ARGUMENT && out == NULL);
    CHECK(axisym_preset("tau-triangular", NULL) == AXISYM_E_ARGUMENT);
    CHECK(axisym_preset("tau-triangular", &m) == AXISYM_OK && m != NULL);

    /* robot files */
    memset(error, 'x', sizeof error);
    s = axisym_from_toml("name = 1", &out, error, sizeof error);
    CHECK(s == AXISYM_E_ROBOT_FILE && out == NULL);
    CHECK(strncmp(error, "line 1, column 8", 16) == 0);
    CHECK(memchr(error, '\0', sizeof error) != NULL);
    memset(error, 'x', sizeof error);
    s = axisym_from_toml(
        "name = \"bad\"\n[home]\ntcp = [1.2, 0.0, 0.0]\nyaw = 0.0\n"
        "[[arm]]\nmode = \"right\"\n[[arm.link]]\na = 0.6\nh = 0.0\nl = -1.2\np = [0.05, 0.1, 0.0]\n",
        &out, error, sizeof error);
    CHECK(s == AXISYM_E_ROBOT_FILE && out == NULL);
    CHECK(strstr(error, "must be positive") != NULL || strstr(error, "three arms") != NULL);
    fprintf(stderr, "robot-file message: %s\n", error);
    memset(tiny, 'x', sizeof tiny);
    CHECK(axisym_from_toml("name = 1", &out, tiny, sizeof tiny) == AXISYM_E_ROBOT_FILE);
    CHECK(tiny[sizeof tiny - 1] == '\0' && strlen(tiny) == sizeof tiny - 1 &&
          strncmp(tiny, "line 1,", 7) == 0);
    memset(tiny, 'x', sizeof tiny);
    CHECK(axisym_from_toml("name = 1", &out, tiny, 0) == AXISYM_E_ROBOT_FILE && tiny[0] == 'x');
    CHECK(axisym_from_toml("name = 1", &out, NULL, 100) == AXISYM_E_ROBOT_FILE && out == NULL);
    CHECK(axisym_from_toml("\xff\xfe", &out, error, sizeof error) == AXISYM_E_ROBOT_FILE);
    CHECK(strstr(error, "UTF-8") != NULL);
    CHECK(axisym_from_toml(NULL, &out, error, sizeof error) == AXISYM_E_ARGUMENT);
    CHECK(strstr(error, "`text`") != NULL);
    CHECK(axisym_from_toml("name = 1", NULL, error, sizeof error) == AXISYM_E_ARGUMENT);
    CHECK(strstr(error, "`out`") != NULL);

    /* inverse kinematics */
    CHECK(axisym_ik(NULL, tcp, NULL, q, &phi) == AXISYM_E_ARGUMENT);
    CHECK(axisym_ik(m, NULL, NULL, q, &phi) == AXISYM_E_ARGUMENT);
    CHECK(axisym_ik(m, tcp, NULL, NULL, &phi) == AXISYM_E_ARGUMENT);
    CHECK(axisym_ik(m, tcp, NULL, q, NULL) == AXISYM_E_ARGUMENT);
    CHECK(axisym_ik(m, far, NULL, q, &phi) == AXISYM_UNREACHABLE);
    CHECK(axisym_ik(m, nan3, NULL, q, &phi) == AXISYM_INVALID);
    CHECK(axisym_ik(m, inf3, NULL, q, &phi) == AXISYM_INVALID);
    CHECK(untouched3(q) && phi == 7.0);
    CHECK(axisym_ik(m, tcp, NULL, q, &phi) == AXISYM_OK && fabs(phi) < 3.2);

    /* forward kinematics */
    CHECK(axisym_fk(NULL, q, NULL, NULL, x, &yaw) == AXISYM_E_ARGUMENT);
    CHECK(axisym_fk(m, NULL, NULL, NULL, x, &yaw) == AXISYM_E_ARGUMENT);
    CHECK(axisym_fk(m, q, q, NULL, x, &yaw) == AXISYM_E_ARGUMENT);
    CHECK(axisym_fk(m, q, NULL, pose, x, &yaw) == AXISYM_E_ARGUMENT);
    CHECK(axisym_fk(m, q, NULL, NULL, NULL, &yaw) == AXISYM_E_ARGUMENT);
    CHECK(axisym_fk(m, q, NULL, NULL, x, NULL) == AXISYM_E_ARGUMENT);
    CHECK(axisym_fk(m, nan3, NULL, NULL, x, &yaw) == AXISYM_INVALID);
    CHECK(untouched3(x) && yaw == 7.0);
    CHECK(axisym_fk(m, q, NULL, NULL, x, &yaw) == AXISYM_OK && fabs(x[0] - 1.2) < 1e-9);

    /* every solution, home, the method */
    CHECK(axisym_ik_all(m, tcp, NULL, NULL, 4, &count) == AXISYM_E_ARGUMENT && count == 99);
    CHECK(axisym_ik_all(m, tcp, &all_q[0][0], all_phi, AXISYM_MAX_SOLUTIONS, NULL) == AXISYM_E_ARGUMENT);
    CHECK(axisym_ik_all(m, far, NULL, NULL, 0, &count) == AXISYM_UNREACHABLE && count == 99);
    CHECK(axisym_ik_all(m, tcp, &all_q[0][0], all_phi, AXISYM_MAX_SOLUTIONS, &count) == AXISYM_OK);
    CHECK(count >= 1 && count <= AXISYM_MAX_SOLUTIONS);
    CHECK(axisym_home(NULL, hq, ht, &hphi) == AXISYM_E_ARGUMENT);
    CHECK(axisym_home(m, hq, NULL, &hphi) == AXISYM_E_ARGUMENT);
    CHECK(axisym_home(m, hq, ht, &hphi) == AXISYM_OK);
    CHECK(strcmp(axisym_ik_method(m), "triangular") == 0);
    CHECK(strcmp(axisym_ik_method(NULL), "unknown") == 0);

    /* status names: static, never NULL */
    CHECK(strcmp(axisym_status_name(AXISYM_OK), "ok") == 0);
    CHECK(strcmp(axisym_status_name(AXISYM_UNREACHABLE), "unreachable") == 0);
    CHECK(strcmp(axisym_status_name(AXISYM_SINGULAR), "singular") == 0);
    CHECK(strcmp(axisym_status_name(AXISYM_NO_CONVERGENCE), "no-convergence") == 0);
    CHECK(strcmp(axisym_status_name(AXISYM_INVALID), "invalid") == 0);
    CHECK(strcmp(axisym_status_name(AXISYM_OTHER_ASSEMBLY), "other-assembly") == 0);
    CHECK(strcmp(axisym_status_name(AXISYM_E_ARGUMENT), "bad-argument") == 0);
    CHECK(strcmp(axisym_status_name(AXISYM_E_UNKNOWN_PRESET), "unknown-preset") == 0);
    CHECK(strcmp(axisym_status_name(AXISYM_E_ROBOT_FILE), "invalid-robot-file") == 0);
    CHECK(strcmp(axisym_status_name(AXISYM_E_INTERNAL), "internal-failure") == 0);
    CHECK(strcmp(axisym_status_name(6), "unknown") == 0);
    CHECK(strcmp(axisym_status_name(-5), "unknown") == 0);
    CHECK(strcmp(axisym_status_name(-2147483647 - 1), "unknown") == 0);

    axisym_free(m);
    axisym_free(NULL);
    printf("errors: %d passed, %d failed\n", passed, failed);
    return failed == 0 ? 0 : 1;
}
