//! Every WGSL kernel parses and validates with naga (no GPU needed), binds
//! exactly the storage buffers the host declares with the same access, and
//! the uniform structs have the sizes of their Rust twins.

use lpmsph::backend::gpu::kernels::{Access, ALL};
use lpmsph::backend::gpu::params::{GroupRow, MaterialRow, SceneParams, StepParams};

fn module(src: &str, name: &str) -> naga::Module {
    naga::front::wgsl::parse_str(src).unwrap_or_else(|e| panic!("{name}.wgsl: {}", e.emit_to_string(src)))
}

#[test]
fn every_kernel_validates() {
    for k in ALL {
        let src = k.source();
        let m = module(&src, k.name);
        let mut v = naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty());
        v.validate(&m)
            .unwrap_or_else(|e| panic!("{}.wgsl does not validate: {}", k.name, e.emit_to_string(&src)));
        assert!(m.entry_points.iter().any(|e| e.name == "main"), "{}: no entry point main", k.name);
    }
}

#[test]
fn bindings_match_the_host() {
    for k in ALL {
        let m = module(&k.source(), k.name);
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
        let mut want = k.bindings.to_vec();
        want.sort_by_key(|b| b.0);
        assert_eq!(found, want, "{}: WGSL bindings differ from the host's list", k.name);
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
