//! Every WGSL kernel (the solid's and the fluid's `sph_*`) parses and
//! validates with naga (no GPU needed), binds exactly the storage buffers the
//! host declares with the same access, and the uniform structs have the sizes
//! and offsets of their Rust twins.

use lpmsph::backend::gpu::fluid_kernels::{self, FluidParams};
use lpmsph::backend::gpu::kernels::{Access, ALL};
use lpmsph::backend::gpu::params::{GroupRow, MaterialRow, SceneParams, StepParams};

/// (name, full source, host bindings) of every kernel, solid and fluid.
fn every_kernel() -> Vec<(&'static str, String, Vec<(u32, Access)>)> {
    let mut v: Vec<_> = ALL.iter().map(|k| (k.name, k.source(), k.bindings.to_vec())).collect();
    v.extend(fluid_kernels::ALL.iter().map(|k| (k.name, k.source(), k.bindings.to_vec())));
    v
}

fn module(src: &str, name: &str) -> naga::Module {
    naga::front::wgsl::parse_str(src).unwrap_or_else(|e| panic!("{name}.wgsl: {}", e.emit_to_string(src)))
}

#[test]
fn every_kernel_validates() {
    let all = every_kernel();
    assert!(
        all.iter().filter(|k| k.0.starts_with("sph_")).count() >= 8,
        "the fluid kernels are listed"
    );
    for (name, src, _) in &all {
        let m = module(src, name);
        let mut v = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty());
        v.validate(&m)
            .unwrap_or_else(|e| panic!("{name}.wgsl does not validate: {}", e.emit_to_string(src)));
        assert!(m.entry_points.iter().any(|e| e.name == "main"), "{name}: no entry point main");
    }
}

#[test]
fn every_fluid_kernel_file_is_listed() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("kernels");
    let listed: Vec<&str> = fluid_kernels::ALL.iter().map(|k| k.name).collect();
    for e in std::fs::read_dir(&dir).unwrap() {
        let name = e.unwrap().file_name().into_string().unwrap();
        if let Some(stem) = name.strip_prefix("sph_").and_then(|s| s.strip_suffix(".wgsl")) {
            if stem != "common" {
                assert!(
                    listed.contains(&format!("sph_{stem}").as_str()),
                    "kernels/{name} is not in fluid_kernels::ALL"
                );
            }
        }
    }
}

#[test]
fn bindings_match_the_host() {
    for (name, src, bindings) in every_kernel() {
        let k = Kernel { name, bindings };
        let m = module(&src, k.name);
        let mut found: Vec<(u32, Access)> = m
            .global_variables
            .iter()
            .filter_map(|(_, g)| match (g.space, &g.binding) {
                (naga::AddressSpace::Storage { access }, Some(b)) => {
                    assert_eq!(b.group, 0, "{}: storage buffer {:?} outside group 0", k.name, g.name);
                    let a = if access.contains(naga::StorageAccess::STORE) {
                        Access::ReadWrite
                    } else {
                        Access::Read
                    };
                    Some((b.binding, a))
                }
                _ => None,
            })
            .collect();
        found.sort_by_key(|b| b.0);
        let mut want = k.bindings.clone();
        want.sort_by_key(|b| b.0);
        assert_eq!(found, want, "{}: WGSL bindings differ from the host's list", k.name);
    }
}

struct Kernel {
    name: &'static str,
    bindings: Vec<(u32, Access)>,
}

#[test]
fn fluid_uniform_layout_matches_rust() {
    use std::mem::offset_of;
    let m = module(&fluid_kernels::SPH_INTERACTION.source(), "sph_interaction");
    let (_, ty) = m
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some("Fluid"))
        .expect("struct Fluid");
    let naga::TypeInner::Struct { members, span } = &ty.inner else {
        panic!("Fluid is not a struct")
    };
    assert_eq!(*span as usize, std::mem::size_of::<FluidParams>());
    let want = [
        ("n", offset_of!(FluidParams, n)),
        ("ncells", offset_of!(FluidParams, ncells)),
        ("nx", offset_of!(FluidParams, nx)),
        ("nz", offset_of!(FluidParams, nz)),
        ("cell", offset_of!(FluidParams, cell)),
        ("h", offset_of!(FluidParams, h)),
        ("ad", offset_of!(FluidParams, ad)),
        ("inv_w_dp", offset_of!(FluidParams, inv_w_dp)),
        ("kernel", offset_of!(FluidParams, kernel)),
        ("visc", offset_of!(FluidParams, visc)),
        ("diff", offset_of!(FluidParams, diff)),
        ("log_cap", offset_of!(FluidParams, log_cap)),
        ("rho0", offset_of!(FluidParams, rho0)),
        ("gamma", offset_of!(FluidParams, gamma)),
        ("c0", offset_of!(FluidParams, c0)),
        ("b", offset_of!(FluidParams, b)),
        ("visco", offset_of!(FluidParams, visco)),
        ("visco_bound", offset_of!(FluidParams, visco_bound)),
        ("delta", offset_of!(FluidParams, delta)),
        ("g", offset_of!(FluidParams, g)),
        ("gravity", offset_of!(FluidParams, gravity)),
        ("cfl", offset_of!(FluidParams, cfl)),
        ("dt_min", offset_of!(FluidParams, dt_min)),
        ("domain", offset_of!(FluidParams, domain)),
        ("rho_min", offset_of!(FluidParams, rho_min)),
        ("rho_max", offset_of!(FluidParams, rho_max)),
        ("sps_k", offset_of!(FluidParams, sps_k)),
        ("sps_ci", offset_of!(FluidParams, sps_ci)),
        ("eta2", offset_of!(FluidParams, eta2)),
        ("inv_gamma", offset_of!(FluidParams, inv_gamma)),
        ("shift_coef_h", offset_of!(FluidParams, shift_coef_h)),
        ("shift_tfs", offset_of!(FluidParams, shift_tfs)),
        ("shift_max", offset_of!(FluidParams, shift_max)),
        ("shift_mode", offset_of!(FluidParams, shift_mode)),
        ("damp_n", offset_of!(FluidParams, damp_n)),
        ("dt_fixed", offset_of!(FluidParams, dt_fixed)),
        ("peri", offset_of!(FluidParams, peri)),
        ("damp", offset_of!(FluidParams, damp)),
    ];
    assert_eq!(members.len(), want.len(), "every member of Fluid is checked");
    for (name, off) in want {
        let got = members
            .iter()
            .find(|x| x.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("Fluid.{name} missing"));
        assert_eq!(got.offset as usize, off, "Fluid.{name}");
    }
}

#[test]
fn uniform_layouts_match_rust() {
    let m = module(&lpmsph::backend::gpu::kernels::BOND_FORCE.source(), "bond_force");
    let size_of = |name: &str| -> u32 {
        let (_, ty) = m
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .unwrap_or_else(|| panic!("struct {name} not in common.wgsl"));
        match ty.inner {
            naga::TypeInner::Struct { span, .. } => span,
            _ => panic!("{name} is not a struct"),
        }
    };
    assert_eq!(size_of("Group") as usize, std::mem::size_of::<GroupRow>());
    assert_eq!(size_of("Step") as usize, std::mem::size_of::<StepParams>());
    assert_eq!(size_of("Material") as usize, std::mem::size_of::<MaterialRow>());
    assert_eq!(size_of("Scene") as usize, std::mem::size_of::<SceneParams>());
}

#[test]
fn step_record_offsets_match_rust() {
    use std::mem::offset_of;
    let m = module(&lpmsph::backend::gpu::kernels::BOND_FORCE.source(), "bond_force");
    let members = |name: &str| -> Vec<(String, u32)> {
        let (_, ty) = m
            .types
            .iter()
            .find(|(_, t)| t.name.as_deref() == Some(name))
            .expect("struct exists");
        match &ty.inner {
            naga::TypeInner::Struct { members, .. } => members.iter().map(|x| (x.name.clone().unwrap_or_default(), x.offset)).collect(),
            _ => panic!("{name} is not a struct"),
        }
    };
    let step = members("Step");
    let want = [
        ("kick", offset_of!(StepParams, kick)),
        ("drift", offset_of!(StepParams, drift)),
        ("damping", offset_of!(StepParams, damping)),
        ("damping_max", offset_of!(StepParams, damping_max)),
        ("gravity", offset_of!(StepParams, gravity)),
        ("step", offset_of!(StepParams, step)),
        ("flags", offset_of!(StepParams, flags)),
        ("count", offset_of!(StepParams, count)),
        ("base", offset_of!(StepParams, base)),
        ("groups", offset_of!(StepParams, groups)),
    ];
    for (name, off) in want {
        let got = step
            .iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("Step.{name} missing"));
        assert_eq!(got.1 as usize, off, "Step.{name}");
    }
    let scene = members("Scene");
    for (name, off) in [
        ("slot", offset_of!(SceneParams, slot)),
        ("materials", offset_of!(SceneParams, materials)),
        ("n", offset_of!(SceneParams, n)),
        ("uniform_k", offset_of!(SceneParams, uniform_k)),
    ] {
        let got = scene
            .iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("Scene.{name} missing"));
        assert_eq!(got.1 as usize, off, "Scene.{name}");
    }
    let mat = members("Material");
    for (name, off) in [
        ("k", offset_of!(MaterialRow, k)),
        ("t", offset_of!(MaterialRow, t)),
        ("mass", offset_of!(MaterialRow, mass)),
        ("inv_mass", offset_of!(MaterialRow, inv_mass)),
        ("inv_2v", offset_of!(MaterialRow, inv_2v)),
        ("threshold", offset_of!(MaterialRow, threshold)),
    ] {
        let got = mat
            .iter()
            .find(|(n, _)| n == name)
            .unwrap_or_else(|| panic!("Material.{name} missing"));
        assert_eq!(got.1 as usize, off, "Material.{name}");
    }
}
