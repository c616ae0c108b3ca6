/* The C ABI against the command line, bit for bit: every row of a path
 * through axisym_ik and axisym_fk, seeded as `axisym ik` / `axisym fk` seed
 * consecutive rows, compared with the command line's CSV output.
 *
 *   sweep ROBOT IN.csv CLI_IK.csv CLI_FK.csv
 *
 * ROBOT is a preset name or the path of a robot file; CLI_IK.csv is
 * `axisym ik --robot ROBOT IN.csv`, CLI_FK.csv is `axisym fk --robot ROBOT
 * CLI_IK.csv`. Exit 0 when every row agrees (status and the bits of every
 * value), 1 otherwise. */
#include "axisym.h"
#include "csv.h"

static int same(double a, double b) { return memcmp(&a, &b, sizeof a) == 0; }

static axisym_manipulator *open_robot(const char *robot) {
    axisym_manipulator *m = NULL;
    FILE *f = fopen(robot, "rb");
    if (f) {
        static char text[1 << 16];
        char error[512];
        size_t n = fread(text, 1, sizeof text - 1, f);
        int s;
        fclose(f);
        text[n] = '\0';
        s = axisym_from_toml(text, &m, error, sizeof error);
        if (s != AXISYM_OK) {
            fprintf(stderr, "%s: %s: %s\n", robot, axisym_status_name(s), error);
            exit(2);
        }
    } else if (axisym_preset(robot, &m) != AXISYM_OK) {
        fprintf(stderr, "unknown preset %s\n", robot);
        exit(2);
    }
    return m;
}

int main(int argc, char **argv) {
    csv in, ik, fk;
    axisym_manipulator *m;
    int ix, iy, iz, kq[3], kphi, kstatus, fx[3], fphi, fstatus, j;
    long rows = 0, ok = 0, bad = 0;
    double phi_prev = 0.0, q_prev[3] = {0}, pose_prev[4] = {0};
    int ik_seeded = 0, fk_seeded = 0;
    if (argc != 5) {
        fprintf(stderr, "usage: sweep ROBOT IN.csv CLI_IK.csv CLI_FK.csv\n");
        return 2;
    }
    m = open_robot(argv[1]);
    csv_open(&in, argv[2]);
    csv_open(&ik, argv[3]);
    csv_open(&fk, argv[4]);
    ix = csv_column(&in, "x"), iy = csv_column(&in, "y"), iz = csv_column(&in, "z");
    kq[0] = csv_column(&ik, "q1"), kq[1] = csv_column(&ik, "q2"), kq[2] = csv_column(&ik, "q3");
    kphi = csv_column(&ik, "phi"), kstatus = csv_column(&ik, "status");
    fx[0] = csv_column(&fk, "x"), fx[1] = csv_column(&fk, "y"), fx[2] = csv_column(&fk, "z");
    fphi = csv_column(&fk, "phi"), fstatus = csv_column(&fk, "status");

    while (csv_next(&in)) {
        double tcp[3], q[3] = {NAN, NAN, NAN}, phi = NAN, cli_q[3], x[3], yaw;
        int s, t, row_ok = 1;
        if (!csv_next(&ik) || !csv_next(&fk)) {
            fprintf(stderr, "%s: the command line's output is short\n", argv[1]);
            return 1;
        }
        rows++;
        tcp[0] = csv_number(&in, ix), tcp[1] = csv_number(&in, iy), tcp[2] = csv_number(&in, iz);
        /* inverse: seeded with the previous ok row's yaw, NULL after a failure */
        s = axisym_ik(m, tcp, ik_seeded ? &phi_prev : NULL, q, &phi);
        if (strcmp(axisym_status_name(s), csv_text(&ik, kstatus)) != 0) row_ok = 0;
        for (j = 0; j < 3; ++j) cli_q[j] = csv_number(&ik, kq[j]);
        if (s == AXISYM_OK) {
            for (j = 0; j < 3; ++j) row_ok &= same(q[j], cli_q[j]);
            row_ok &= same(phi, csv_number(&ik, kphi));
            phi_prev = phi;
        }
        ik_seeded = s == AXISYM_OK;
        /* forward, from the command line's q (its input): seeded with the
         * previous ok row's q and pose, NULL NULL after a failure */
        t = axisym_fk(m, cli_q, fk_seeded ? q_prev : NULL, fk_seeded ? pose_prev : NULL, x, &yaw);
        if (strcmp(axisym_status_name(t), csv_text(&fk, fstatus)) != 0) row_ok = 0;
        if (t == AXISYM_OK) {
            for (j = 0; j < 3; ++j) row_ok &= same(x[j], csv_number(&fk, fx[j]));
            row_ok &= same(yaw, csv_number(&fk, fphi));
            for (j = 0; j < 3; ++j) q_prev[j] = cli_q[j], pose_prev[j] = x[j];
            pose_prev[3] = yaw;
        }
        fk_seeded = t == AXISYM_OK;
        ok += s == AXISYM_OK && t == AXISYM_OK;
        if (!row_ok) {
            bad++;
            fprintf(stderr, "%s, %s line %ld: C gives ik %s q = %.17g %.17g %.17g phi = %.17g, "
                    "fk %s; the command line %s, %s\n", argv[1], argv[2], in.row,
                    axisym_status_name(s), q[0], q[1], q[2], phi, axisym_status_name(t),
                    csv_text(&ik, kstatus), csv_text(&fk, fstatus));
        }
    }
    if (csv_next(&ik)) {
        fprintf(stderr, "%s: the command line's output is long\n", argv[1]);
        bad++;
    }
    csv_close(&in), csv_close(&ik), csv_close(&fk);
    axisym_free(m);
    printf("sweep %s %s: %ld rows, %ld ok in both directions, %ld differ\n", argv[1], argv[2],
           rows, ok, bad);
    return bad == 0 && rows > 0 ? 0 : 1;
}
