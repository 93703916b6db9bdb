//! Brittle fracture: failure load of case B, irreversible bond breaking, and
//! an extreme overload that tears the plate without creating energy.

mod common;
use common::*;

const SIGMA_CRIT: f64 = 2.666e6;

#[test]
fn case_b_fails_near_the_lefm_load_and_bonds_never_heal() {
    let d = pipeline("xml_cases/B_failure_load/CaseB_Def.xml", "case_b_5e-3", &[], &[]);
    let first = summary_value(&d, "first_fracture");
    let t_f: f64 = first.split_whitespace().nth(1).expect("a fracture happened").parse().unwrap();
    // Far-field stress: normal traction of BC 'right' (column 7 of Reactions.csv), interpolated at t_f.
    let rows = csv(&d.join("Reactions.csv"));
    let k = rows.iter().position(|r| r[0] >= t_f).expect("reactions after the first fracture");
    let (a, b) = (&rows[k - 1], &rows[k]);
    let s_f = a[6] + (b[6] - a[6]) * (t_f - a[0]) / (b[0] - a[0]);
    println!(
        "case B dp = 5 mm: first fracture at t = {:.3} ms, far-field stress {:.4} MPa, error {:+.2} %",
        t_f * 1e3,
        s_f / 1e6,
        100.0 * (s_f / SIGMA_CRIT - 1.0)
    );
    assert!((s_f / SIGMA_CRIT - 1.0).abs() < 0.10, "far-field stress at first fracture {s_f}");
    // Complete failure: every row of the ligament (W - a = 0.22 m = 44 rows) has failed.
    let failed: usize = summary_value(&d, "failed_particles").parse().unwrap();
    assert!(failed >= 44, "only {failed} particles failed: the crack did not cross the ligament");
    // The load drops: after the crack has crossed, the mean far-field stress over
    // the rest of the run (elastic ringing of the two halves) is near zero.
    let t_done = csv(&d.join("Fracture.csv")).last().unwrap()[0];
    let after: Vec<f64> = rows.iter().filter(|r| r[0] > t_done + 5e-4).map(|r| r[6]).collect();
    let mean = after.iter().sum::<f64>() / after.len() as f64;
    let before = rows.iter().filter(|r| r[0] < t_f).map(|r| r[6]).fold(f64::MIN, f64::max);
    println!(
        "case B: peak {:.3} MPa before failure, mean {:.3} MPa after",
        before / 1e6,
        mean / 1e6
    );
    assert!(
        mean.abs() < 0.2 * before,
        "mean far-field stress after failure {mean} vs peak {before}"
    );
    // Irreversibility: a bond broken in one snapshot is broken in every later one.
    let snaps = lpmsph::io::snapshot::list(&d);
    let mut prev: Option<Vec<u32>> = None;
    for s in &snaps {
        let m = lpmsph::io::snapshot::read(s).unwrap().fields.intact;
        if let Some(p) = &prev {
            let healed = m.iter().zip(p).filter(|(now, before)| *now & !*before != 0).count();
            assert_eq!(healed, 0, "{}: {healed} particles regained a bond", s.display());
        }
        prev = Some(m);
    }
}

#[test]
fn overload_tears_without_nan_or_energy_growth() {
    let d = pipeline("xml_cases/extreme_overload/Overload_Def.xml", "overload", &[], &[]);
    let failed: usize = summary_value(&d, "failed_particles").parse().unwrap();
    assert!(failed > 0, "10 x the strength broke nothing");
    let rows = csv(&d.join("Run.csv"));
    assert!(rows.iter().all(|r| r[3].is_finite() && r[4].is_finite()), "non-finite energy");
    // After the 20 us pulse no work is done: kinetic + strain energy must not grow.
    let after: Vec<f64> = rows.iter().filter(|r| r[0] > 2.5e-5).map(|r| r[3] + r[4]).collect();
    let (e0, emax) = (after[0], after.iter().cloned().fold(f64::MIN, f64::max));
    println!("overload: {failed} particles failed, energy after the pulse {e0:.4e} J, max {emax:.4e} J");
    assert!(emax <= e0 * 1.01, "energy grew from {e0} to {emax} with no work done");
}

#[test]
fn pin_ball_collision_conserves_momentum_and_keeps_bodies_apart() {
    let d = pipeline("xml_cases/collision_blocks/Blocks_Def.xml", "blocks", &[], &[]);
    let (p, _) = last_state(&d);
    let m = 7800.0 * 1e-6; // rho dp^2 t
    let snaps = lpmsph::io::snapshot::list(&d);
    let (mut min_gap, mut p0) = (f64::INFINITY, None::<f64>);
    let mut v_end = [0.0; 2];
    for path in &snaps {
        let s = lpmsph::io::snapshot::read(path).unwrap();
        let f = &s.fields;
        let px: f64 = f.v.iter().map(|v| m * v[0]).sum();
        let p0 = *p0.get_or_insert(px);
        assert!((px / p0 - 1.0).abs() < 1e-6, "t = {}: momentum {px} vs {p0}", s.time);
        // Smallest distance between a particle of block 1 and one of block 2.
        let x: Vec<[f64; 2]> = p.pos.iter().zip(&f.u).map(|(a, u)| [a[0] + u[0], a[1] + u[1]]).collect();
        let right_of_1 = (0..p.len()).filter(|&i| p.mk[i] == 1).map(|i| x[i][0]).fold(f64::MIN, f64::max);
        let left_of_2 = (0..p.len()).filter(|&i| p.mk[i] == 2).map(|i| x[i][0]).fold(f64::MAX, f64::min);
        min_gap = min_gap.min(left_of_2 - right_of_1);
        for (k, mk) in [1u32, 2].iter().enumerate() {
            let idx: Vec<usize> = (0..p.len()).filter(|&i| p.mk[i] == *mk).collect();
            v_end[k] = idx.iter().map(|&i| f.v[i][0]).sum::<f64>() / idx.len() as f64;
        }
    }
    let e: Vec<Vec<f64>> = std::fs::read_to_string(d.join("Run.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|x| x.parse().unwrap_or(f64::NAN)).collect())
        .collect();
    let (e0, emax) = (e[0][3] + e[0][4], e.iter().map(|r| r[3] + r[4]).fold(f64::MIN, f64::max));
    println!(
        "blocks: closest approach of the faces {:.3} dp, final mean velocities {:.4} and {:.4} m/s, energy {e0:.4} J -> max {emax:.4} J",
        min_gap / 1e-3,
        v_end[0],
        v_end[1]
    );
    assert!(min_gap > 0.5e-3, "the blocks came within {min_gap} m (half a particle)");
    assert!(v_end[1] > 0.5, "block 2 was not pushed: {v_end:?}");
    assert!(emax <= 1.001 * e0, "the collision created energy: {e0} -> {emax}");
}

#[test]
fn block_dropped_on_a_wall_stops_on_it_without_passing_in() {
    let d = pipeline("xml_cases/wall_contact/Drop_Def.xml", "drop", &[], &[]);
    let (p, _) = last_state(&d);
    let walls = lpmsph::io::particle_file::read(&d.join("particles.lpm")).unwrap().walls;
    assert_eq!(walls.len(), 150, "three wall layers of 50 particles");
    assert!(d.join("Walls.vtu").exists(), "gencase writes the walls for ParaView");
    let (dp, m, g) = (1e-3, 7800.0 * 1e-6, 9.81);
    let wall_top = walls.pos.iter().map(|w| w[1]).fold(f64::MIN, f64::max);
    let mut min_dist = f64::INFINITY;
    let mut rows = Vec::new();
    for path in &lpmsph::io::snapshot::list(&d) {
        let s = lpmsph::io::snapshot::read(path).unwrap();
        let f = &s.fields;
        let x: Vec<[f64; 2]> = p.pos.iter().zip(&f.u).map(|(a, u)| [a[0] + u[0], a[1] + u[1]]).collect();
        for xi in &x {
            for w in &walls.pos {
                min_dist = min_dist.min(((xi[0] - w[0]).powi(2) + (xi[1] - w[1]).powi(2)).sqrt());
            }
        }
        let n = p.len() as f64;
        let vx = f.v.iter().map(|v| v[0]).sum::<f64>() / n;
        let vz = f.v.iter().map(|v| v[1]).sum::<f64>() / n;
        let z_bottom = x.iter().map(|q| q[1]).fold(f64::MAX, f64::min);
        let z_mean = x.iter().map(|q| q[1]).sum::<f64>() / n;
        rows.push((s.time, vx, vz, z_bottom, z_mean));
    }
    let e = csv(&d.join("Run.csv"));
    // Mechanical energy: kinetic + strain + potential (m g z of the mean height).
    let z0 = rows[0].4;
    let mech: Vec<f64> = e
        .iter()
        .zip(&rows)
        .map(|(r, row)| r[3] + r[4] + 200.0 * m * g * (row.4 - z0))
        .collect();
    let (e0, emax) = (mech[0], mech.iter().copied().fold(f64::MIN, f64::max));
    let last = *rows.last().unwrap();
    let contact = rows.iter().find(|r| r.2 > -0.5).map(|r| r.0).unwrap_or(f64::NAN);
    println!(
        "drop: contact at {:.3} ms, closest approach to a wall particle {:.3} dp, final mean velocity ({:.4}, {:.4}) m/s, bottom row {:.3} dp above the top wall row, energy {e0:.4} J -> max {emax:.4} J, end {:.4} J",
        contact * 1e3,
        min_dist / dp,
        last.1,
        last.2,
        (last.3 - wall_top) / dp,
        mech.last().unwrap()
    );
    // The gap of 1 mm closes at 1 m/s (plus gravity) after ~1 ms; by then
    // the block has moved half a Dp sideways, so its bottom particles meet
    // the wall particles in the dimples between them and touch at a height
    // of sqrt(1 - 1/4) = 0.87 Dp: contact by about 1.13 ms.
    assert!((0.95e-3..1.2e-3).contains(&contact), "contact at {contact} s");
    assert!(
        min_dist > 0.95 * dp,
        "a solid particle came within {:.3} dp of a wall particle",
        min_dist / dp
    );
    assert!(emax <= e0 * 1.001, "the contact created energy: {e0} -> {emax}");
    // The fall is stopped: no downward motion left, no rebound, and the block
    // rests on the wall particles (bottom row between 0.85 and 1 Dp above the
    // top wall row: nested in the dimples, or right on top).
    assert!(last.2.abs() < 0.05, "mean vertical velocity at the end {} m/s", last.2);
    let h = (last.3 - wall_top) / dp;
    assert!((0.85..1.0 + 1e-3).contains(&h), "bottom row {h:.3} dp above the top wall row");
    // A wall of particles is rough: normal-only contact on its bumps takes
    // the horizontal motion too (the model has no friction parameter), but
    // never speeds the block up.
    assert!(
        last.1.abs() < 0.5,
        "mean horizontal velocity {} m/s (0.5 before the impact)",
        last.1
    );
}
