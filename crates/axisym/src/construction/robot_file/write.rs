//! A description written back as a robot file.

use crate::model::spec::ManipulatorSpec;
use crate::model::stiffness::PerArm;

/// Writes a description as a robot file (shortest round-trip floats).
///
/// ```
/// let spec = axisym::presets::spec("symmetric-parallel").unwrap();
/// let back = axisym::robot_file::parse_spec(&axisym::robot_file::to_toml(&spec)).unwrap();
/// assert_eq!(back, spec);
/// ```
pub fn to_toml(spec: &ManipulatorSpec) -> String {
    use core::fmt::Write;
    let mut out = String::new();
    let f = |v: f64| {
        let mut s = format!("{v:?}");
        if !s.contains('.') && !s.contains('e') && !s.contains("inf") && !s.contains("NaN") {
            s.push_str(".0");
        }
        s
    };
    let v3 = |v: [f64; 3]| format!("[{}, {}, {}]", f(v[0]), f(v[1]), f(v[2]));
    let _ = writeln!(out, "name = {}", toml_string(&spec.name));
    if !spec.description.is_empty() {
        let _ = writeln!(out, "description = {}", toml_string(&spec.description));
    }
    let _ = writeln!(
        out,
        "\n[home]\ntcp = {}\nyaw = {}",
        v3(spec.home.tcp),
        f(spec.home.yaw)
    );
    if let Some(q) = spec.home.q {
        let _ = writeln!(out, "q = {}", v3(q));
    }
    if !spec.limits.is_unlimited() {
        let _ = writeln!(out, "\n[limits]");
        if let Some(r) = spec.limits.column_radius {
            let _ = writeln!(out, "column_radius = {}", f(r));
        }
        if let Some(c) = spec.limits.joint_cone {
            let _ = writeln!(out, "joint_cone = {}", f(c));
        }
    }
    if !spec.drives.is_empty() {
        let _ = writeln!(out, "\n[drives]");
        for (field, values) in spec.drives.fields() {
            if let Some(v) = values {
                let _ = writeln!(out, "{field} = {}", v3(v));
            }
        }
        if let Some(p) = spec.drives.position {
            let r = |k: usize| format!("[{}, {}]", f(p[k][0]), f(p[k][1]));
            let _ = writeln!(out, "position = [{}, {}, {}]", r(0), r(1), r(2));
        }
    }
    if let Some(mass) = &spec.mass {
        let _ = writeln!(out, "\n[mass]\ngravity = {}", f(mass.gravity));
        let _ = writeln!(out, "arm_inertia = {}", v3(mass.arm_inertia));
        if !mass.link_mass.is_empty() {
            let values: Vec<String> = mass.link_mass.iter().map(|v| f(*v)).collect();
            let _ = writeln!(out, "link_mass = [{}]", values.join(", "));
        }
        let _ = writeln!(out, "platform_mass = {}", f(mass.platform_mass));
        let _ = writeln!(out, "platform_com = {}", v3(mass.platform_com));
        let _ = writeln!(out, "platform_inertia_z = {}", f(mass.platform_inertia_z));
        let _ = writeln!(out, "payload = {}", f(mass.payload));
    }
    let per_arm = |v: PerArm| match v {
        PerArm::All(x) => f(x),
        PerArm::Each(x) => v3(x),
    };
    if let Some(s) = &spec.stiffness {
        let _ = writeln!(out, "\n[stiffness]");
        if let Some(v) = s.link_ea {
            let _ = writeln!(out, "link_ea = {}", per_arm(v));
        }
        if let Some(v) = s.drive {
            let _ = writeln!(out, "drive = {}", per_arm(v));
        }
        if let Some(b) = &s.beam {
            let _ = writeln!(out, "\n[stiffness.beam]");
            for (field, value) in b.fields() {
                if let Some(v) = value {
                    let _ = writeln!(out, "{field} = {}", per_arm(v));
                }
            }
        }
    }
    let mut index = 0;
    for arm in &spec.arms {
        let _ = writeln!(out, "\n[[arm]]\nmode = \"{}\"", arm.mode);
        if arm.offset != 0.0 {
            let _ = writeln!(out, "offset = {}", f(arm.offset));
        }
        for link in &arm.links {
            let _ = writeln!(
                out,
                "[[arm.link]]\na = {}\nh = {}\nl = {}\np = {}",
                f(link.a),
                f(link.h),
                f(link.l),
                v3(link.p)
            );
            if link.theta != 0.0 {
                let _ = writeln!(out, "theta = {}", f(link.theta));
            }
            let own = spec
                .stiffness
                .as_ref()
                .and_then(|s| s.link_ea_own.get(index));
            if let Some(Some(ea)) = own {
                let _ = writeln!(out, "ea = {}", f(*ea));
            }
            index += 1;
        }
    }
    out
}

fn toml_string(s: &str) -> String {
    let mut out = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => out.push_str("\\\""),
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            c if c.is_control() => out.push_str(&format!("\\u{:04X}", c as u32)),
            c => out.push(c),
        }
    }
    out.push('"');
    out
}
