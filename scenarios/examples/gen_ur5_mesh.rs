//! Writes the library's mesh UR5 (`scenarios/library/robots/ur5_mesh.urdf` and
//! `ur5_mesh/meshes/*.stl`) from `ur5.urdf`; see `argus_scenarios::meshgen`.

fn main() -> Result<(), argus_scenarios::ScenarioError> {
    let robots = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("library/robots");
    for f in argus_scenarios::meshgen::write_generated(&robots)? {
        println!("{}", f.display());
    }
    Ok(())
}
