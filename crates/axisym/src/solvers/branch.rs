//! Home's branch (DESIGN §2): whether a root of the coupled arm's equation is
//! in the arm's working mode, on home's yaw branch and regular. Shared by
//! every IK method and the forward kinematics.

use crate::formulas::coupled::Root;
use crate::manipulator::Manipulator;
use crate::model::singularity::{Singularity, ARM_LINK_SINGULAR, YAW_MERGE_SINGULAR};

/// How a root of the coupled equation relates to the arm's declared mode and
/// home's branch.
pub(crate) enum Verdict {
    /// On home's branch, in the arm's mode, regular.
    Valid,
    /// On home's branch and in mode, but singular.
    Singular(Singularity),
    /// Another branch or mode.
    Other,
}

pub(crate) fn judge(m: &Manipulator, root: &Root) -> Verdict {
    let mode = m.constraints[0].mode;
    if root.modes != [mode, mode] && root.sin_qd.iter().all(|&s| s >= ARM_LINK_SINGULAR) {
        return Verdict::Other;
    }
    for (n, &s) in root.sin_qd.iter().enumerate() {
        if s < ARM_LINK_SINGULAR {
            let c = &m.constraints[n];
            return Verdict::Singular(Singularity::ArmLinkCollinear {
                arm: c.arm + 1,
                link: c.link + 1,
                sin_qd: s,
            });
        }
    }
    if root.slope.abs() < YAW_MERGE_SINGULAR {
        return Verdict::Singular(Singularity::YawRootsMerge {
            slope: root.slope.abs(),
        });
    }
    if (root.slope > 0.0) == m.branch {
        Verdict::Valid
    } else {
        Verdict::Other
    }
}
