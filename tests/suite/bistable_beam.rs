//! The shipped cosine-shaped bistable beam (`bistable_beam`), one initially curved link: as made
//! it is unstressed (its first stable state); under its mid-span load it deflects as the same beam
//! built of two curved links welded at the apex with the load on the weld.

fn model(text: &str) -> gmsm_mechanism::model::Model {
    gmsm_mechanism::scene::from_toml(text, "<bistable>").unwrap_or_else(|e| panic!("{e}"))
}

fn solve(text: &str) -> gmsm_mechanism::results::StaticResult {
    gmsm_mechanism::statics::solve_static(&model(text)).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn as_made_the_bistable_beam_is_unstressed_and_its_ends_are_level() {
    let text = gmsm_mechanism::builtin::text("bistable_beam").unwrap();
    let m = model(text);
    let beam = &m.links[0];
    let (end, rise) = (beam.end_position(true), beam.position(0.5).y);
    eprintln!(
        "as made: ends at ({:.12e}, {:.3e}) m, end angle {:.1e}, rise {rise:.6e} m",
        end.x,
        end.y,
        beam.end_angle(true)
    );
    // The tabulated curvature is the cosine's to its linear interpolation: the span comes out
    // 0.36 um long, the rise 0.2 % low.
    assert!((end.x - 0.04).abs() < 1e-6 && end.y.abs() < 1e-15 && beam.end_angle(true).abs() < 1e-15);
    assert!((rise / 0.0012 - 1.0).abs() < 3e-3, "{rise}");
    let unloaded = solve(&text.replace("force = [0.0, -1.0]", "force = [0.0, 0.0]"));
    let (strain, dy) = (unloaded.strain_energy, unloaded.probe("apex.dy").unwrap());
    // Unloaded it stays put, to Newton's tolerance (about 1e-10 of the span in positions).
    eprintln!("unloaded: strain energy {strain:.1e} J, apex dy {dy:.1e} m (loaded: 2.6e-6 J, -5.2e-6 m)");
    assert!(strain < 1e-15 && dy.abs() < 1e-9 * 0.04, "{strain} {dy}");
}

#[test]
fn one_curved_link_deflects_as_two_welded_at_the_apex() {
    let step = std::env::var("STEP").unwrap_or("0.0025".into());
    let text = &gmsm_mechanism::builtin::text("bistable_beam")
        .unwrap()
        .replace("step = 0.0025", &format!("step = {step}"));
    let one = solve(text);
    // The two halves: each half of the table, u rescaled; the second starts where the first ends.
    let m = model(text);
    let beam = &m.links[0];
    let gmsm_mechanism::shape::Curvature::Table { u, kappa } = &beam.props.curvature else {
        panic!("a table")
    };
    let half = u.len() / 2;
    let table = |us: &[f64], ks: &[f64], from: f64| {
        let us: Vec<String> = us.iter().map(|x| format!("{:?}", 2.0 * (x - from))).collect();
        let ks: Vec<String> = ks.iter().map(|k| format!("{k:?}")).collect();
        format!("curvature_table = {{ u = [{}], value = [{}] }}", us.join(", "), ks.join(", "))
    };
    let (first, second) = (table(&u[..=half], &kappa[..=half], 0.0), table(&u[half..], &kappa[half..], 0.5));
    let apex = beam.position(0.5);
    let l = beam.props.length;
    let start = text.find("[[links]]").unwrap();
    let links_end = text.find("[[joints]]").unwrap();
    let links = format!(
        "[[links]]\nname = \"beam\"\nlength = {:?}\nmaterial = \"spring_steel\"\nsection = \"blade\"\nstart = [0.0, 0.0]\naxial = true\n{first}\n\n\
         [[links]]\nname = \"other\"\nlength = {:?}\nmaterial = \"spring_steel\"\nsection = \"blade\"\nstart = [{:?}, {:?}]\nangle = {:?}\naxial = true\n{second}\n\n",
        0.5 * l,
        0.5 * l,
        apex.x,
        apex.y,
        beam.angle_at(0.5)
    );
    let two = format!("{}{links}{}", &text[..start], &text[links_end..])
        .replace("ends = [\"beam.end\"]        # at the curved link's end, (0.04, 0)", "ends = [\"other.end\"]")
        .replace(
            "[[loads]]\nname = \"push\"\nlink = \"beam\"\nu = 0.5\nforce = [0.0, -1.0]",
            "[[joints]]\nname = \"apex\"\nkind = \"weld\"\nends = [\"beam.end\", \"other.start\"]\nforce = [0.0, -1.0]",
        )
        .replace("at = { link = \"beam\", u = 0.5 }", "at = \"other.start\"");
    let two = solve(&two);
    let (a, b) = (one.probe("apex.dy").unwrap(), two.probe("apex.dy").unwrap());
    let (ma, mb) = (one.probe("root.moment").unwrap(), two.probe("root.moment").unwrap());
    eprintln!(
        "apex dy: one link {a:.12e} m, two welded {b:.12e} m ({:.1e}); root moment {ma:.9e} vs {mb:.9e} N m",
        a - b
    );
    // To Newton's tolerance (a scaled residual of 1e-10: positions to about 1e-10 of the span),
    // whatever the RK4 step.
    assert!((a - b).abs() < 1e-9 * 0.04, "{a} {b}");
    assert!((ma - mb).abs() < 1e-5 * ma.abs());
    // The beam is arched: the 1 N at the apex is carried mostly in compression, 6.8 N per side.
    assert!(one.reactions[0].force[0] > 5.0 && (one.reactions[0].force[1] - 0.5).abs() < 1e-9);
}
