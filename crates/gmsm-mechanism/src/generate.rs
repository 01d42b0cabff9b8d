//! Scenes generated in code, for scaling studies: a chain of identical links.

use std::fmt::Write as _;

/// A multi-link cantilever of `links` identical aluminium strips welded end to end along +x,
/// clamped at the origin and loaded by a tip force pulse; `subintervals` per link.
pub fn chain_toml(links: usize, subintervals: usize, t_end: f64) -> String {
    let mut s = format!(
        r#"# A chain of {links} identical links welded end to end (generated: scaling studies).
[scene]
name = "chain_{links}"
description = "cantilever of {links} welded links with a tip force pulse"

[analysis]
t_end = {t_end}
dt = 0.005
integrator = {{ kind = "generalized_alpha", rho_inf = 0.9 }}
subintervals = {subintervals}
step = 0.005

[materials.aluminium]
E = 70e9
rho = 2710.0

[sections.strip]
rectangle = {{ b = 0.02, t = 0.002 }}

[inputs.pulse]
kind = "sine_pulse"
amplitude = 0.5
half_period = 0.1
until = 0.1
"#
    );
    let length = 1.0 / links as f64;
    for i in 0..links {
        let _ = write!(
            s,
            "\n[[links]]\nname = \"l{i}\"\nlength = {length}\nmaterial = \"aluminium\"\nsection = \"strip\"\nstart = [{}, 0.0]\n",
            i as f64 * length
        );
    }
    s.push_str(
        "\n[[joints]]\nname = \"root\"\nkind = \"ground\"\nends = [\"l0.start\"]\nrotation = \"clamped\"\n",
    );
    for i in 1..links {
        let _ = write!(
            s,
            "\n[[joints]]\nname = \"w{i}\"\nkind = \"weld\"\nends = [\"l{}.end\", \"l{i}.start\"]\n",
            i - 1
        );
    }
    let _ = write!(
        s,
        "\n[[joints]]\nname = \"tip\"\nkind = \"free\"\nends = [\"l{}.end\"]\nforce = [0.0, \"pulse\"]\n\n[[probes]]\nname = \"tip\"\nat = \"l{}.end\"\nquantities = [\"dy\"]\n",
        links - 1,
        links - 1
    );
    s
}

#[cfg(test)]
mod tests {

    #[test]
    fn generated_chains_validate() {
        for n in [1, 2, 7] {
            let m = crate::scene::from_toml(&super::chain_toml(n, 10, 0.1), "<chain>").unwrap();
            assert_eq!(m.links.len(), n);
            assert_eq!(m.joints.len(), n + 1);
        }
    }
}
