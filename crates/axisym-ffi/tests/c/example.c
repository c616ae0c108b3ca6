/* The paper's radial sweep from C: x from 0.5 to 2.0 m, each pose seeded
 * with the previous one's yaw, as `axisym ik` does. */
#include <stdio.h>
#include "axisym.h"

int main(void) {
    axisym_manipulator *robot = NULL;
    double q[3], phi = 0.0;
    int i, status = AXISYM_E_ARGUMENT;
    if (axisym_preset("tau-triangular", &robot) != AXISYM_OK) return 1;
    for (i = 0; i <= 150; i++) {
        double tcp[3] = {0.5 + 0.01 * i, 0.0, 0.0};
        /* seed: the previous pose's yaw if it solved, else NULL (cold) */
        status = axisym_ik(robot, tcp, status == AXISYM_OK ? &phi : NULL, q, &phi);
        if (status != AXISYM_OK) printf("x = %.2f: %s\n", tcp[0], axisym_status_name(status));
        else if (i % 50 == 0) printf("x = %.2f: q = %.6f %.6f %.6f, yaw %.6f\n", tcp[0], q[0], q[1], q[2], phi);
    }
    axisym_free(robot);
    return status == AXISYM_OK ? 0 : 1;
}
