//! Reference tangents for Penumbra's MikkTSpace generator (engine/src/scene/mikktspace.cpp).
//!
//! Builds the test meshes, runs the `mikktspace` crate on each and writes one little-endian
//! file that holds both, so that the C++ test reads the very same input bits:
//!
//!   "PTAN", u32 version (1), u32 mesh count, then per mesh:
//!   u32 name length, name bytes (UTF-8),
//!   u32 vertex count V, u32 index count I,
//!   V x (position f32x3, normal f32x3, uv f32x2)   glTF UVs: origin top left, v down
//!   I x u32 indices                                  triangle list, counter-clockwise
//!   I x (tangent f32x4)                              per corner, w = +-1 (glTF TANGENT)
//!
//! UV convention: MikkTSpace expects v up, glTF stores v down, so the crate is given
//! (u, 1 - v) and its w is written unchanged. Penumbra does the same flip.
//!
//! scripts/make-tangent-reference.sh runs it: cargo run --release -- OUT.bin

use std::io::Write;

#[derive(Default)]
struct Mesh {
    name: &'static str,
    positions: Vec<[f32; 3]>,
    normals: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    indices: Vec<u32>,
}

impl Mesh {
    fn new(name: &'static str) -> Self {
        Mesh {
            name,
            ..Default::default()
        }
    }

    fn vertex(&mut self, p: [f32; 3], n: [f32; 3], uv: [f32; 2]) -> u32 {
        self.positions.push(p);
        self.normals.push(normalize(n));
        self.uvs.push(uv);
        (self.positions.len() - 1) as u32
    }

    /// A triangle wound counter-clockwise about its vertices' normals (the generators below
    /// need not care about winding). Triangles with no area keep the order given.
    fn triangle(&mut self, a: u32, b: u32, c: u32) {
        let p = |i: u32| self.positions[i as usize];
        let n = |i: u32| self.normals[i as usize];
        let face = cross(sub(p(b), p(a)), sub(p(c), p(a)));
        let smooth = add(add(n(a), n(b)), n(c));
        if dot(face, smooth) < 0.0 {
            self.indices.extend([a, c, b]);
        } else {
            self.indices.extend([a, b, c]);
        }
    }

    /// Two triangles (a, b, c) and (a, c, d) for the quad a b c d.
    fn quad(&mut self, a: u32, b: u32, c: u32, d: u32) {
        self.triangle(a, b, c);
        self.triangle(a, c, d);
    }
}

/// The mikktspace crate's view of a mesh, and where it writes the per-corner tangents.
struct Corners<'a> {
    mesh: &'a Mesh,
    tangents: Vec<[f32; 4]>,
}

impl Corners<'_> {
    fn vertex(&self, face: usize, vert: usize) -> usize {
        self.mesh.indices[face * 3 + vert] as usize
    }
}

impl mikktspace::Geometry for Corners<'_> {
    fn num_faces(&self) -> usize {
        self.mesh.indices.len() / 3
    }
    fn num_vertices_of_face(&self, _face: usize) -> usize {
        3
    }
    fn position(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.positions[self.vertex(face, vert)]
    }
    fn normal(&self, face: usize, vert: usize) -> [f32; 3] {
        self.mesh.normals[self.vertex(face, vert)]
    }
    fn tex_coord(&self, face: usize, vert: usize) -> [f32; 2] {
        let [u, v] = self.mesh.uvs[self.vertex(face, vert)];
        [u, 1.0 - v] // glTF's v points down; MikkTSpace's up
    }
    fn set_tangent_encoded(&mut self, tangent: [f32; 4], face: usize, vert: usize) {
        self.tangents[face * 3 + vert] = tangent;
    }
}

fn add(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}
fn sub(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}
fn dot(a: [f32; 3], b: [f32; 3]) -> f32 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
fn cross(a: [f32; 3], b: [f32; 3]) -> [f32; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
fn normalize(a: [f32; 3]) -> [f32; 3] {
    let len = dot(a, a).sqrt();
    [a[0] / len, a[1] / len, a[2] / len]
}

/// A grid of nx x ny quads; `at(i, j)` gives vertex (i, j)'s position, normal and uv.
fn grid(
    mesh: &mut Mesh,
    nx: u32,
    ny: u32,
    at: impl Fn(u32, u32) -> ([f32; 3], [f32; 3], [f32; 2]),
) {
    let first = mesh.positions.len() as u32;
    for j in 0..=ny {
        for i in 0..=nx {
            let (p, n, uv) = at(i, j);
            mesh.vertex(p, n, uv);
        }
    }
    let v = |i: u32, j: u32| first + j * (nx + 1) + i;
    for j in 0..ny {
        for i in 0..nx {
            mesh.quad(v(i, j), v(i + 1, j), v(i + 1, j + 1), v(i, j + 1));
        }
    }
}

/// Latitude-longitude sphere: one vertex at the north pole, one per segment at the south
/// pole, and a seam where u = 0 and u = 1 are separate vertices.
fn uv_sphere() -> Mesh {
    let (segments, rings) = (10u32, 6u32);
    let mut m = Mesh::new("uv_sphere");
    let pi = std::f32::consts::PI;
    let north = m.vertex([0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.0]);
    let mut ring = Vec::new();
    for r in 1..rings {
        let theta = pi * r as f32 / rings as f32;
        ring.push(m.positions.len() as u32);
        for s in 0..=segments {
            let phi = 2.0 * pi * s as f32 / segments as f32;
            let p = [
                theta.sin() * phi.cos(),
                theta.cos(),
                -theta.sin() * phi.sin(),
            ];
            m.vertex(p, p, [s as f32 / segments as f32, r as f32 / rings as f32]);
        }
    }
    let south: Vec<u32> = (0..segments)
        .map(|s| {
            m.vertex(
                [0.0, -1.0, 0.0],
                [0.0, -1.0, 0.0],
                [(s as f32 + 0.5) / segments as f32, 1.0],
            )
        })
        .collect();
    for s in 0..segments {
        m.triangle(north, ring[0] + s, ring[0] + s + 1);
        for r in 0..(rings - 2) as usize {
            let (a, b) = (ring[r] + s, ring[r + 1] + s);
            m.quad(a, b, b + 1, a + 1);
        }
        let last = ring[(rings - 2) as usize];
        m.triangle(last + s, south[s as usize], last + s + 1);
    }
    m
}

/// A sphere's cap of thin triangles around one pole vertex: more triangles at a vertex than
/// Penumbra averages pair by pair, and tangents that turn all the way round it, so that
/// opposite triangles are kept apart.
fn pole_fan(name: &'static str, segments: u32) -> Mesh {
    let mut m = Mesh::new(name);
    let theta = 0.3f32;
    let pole = m.vertex([0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.5, 0.0]);
    let ring = m.positions.len() as u32;
    for s in 0..=segments {
        let phi = 2.0 * std::f32::consts::PI * s as f32 / segments as f32;
        let p = [
            theta.sin() * phi.cos(),
            theta.cos(),
            -theta.sin() * phi.sin(),
        ];
        m.vertex(p, p, [s as f32 / segments as f32, 0.1]);
    }
    for s in 0..segments {
        m.triangle(pole, ring + s, ring + s + 1);
    }
    m
}

/// Flat grid facing +z whose right half is a mirror image in u (as glTF's
/// NormalTangentMirrorTest): the seam column x = 0 is shared by both halves.
fn mirror_u_grid() -> Mesh {
    let mut m = Mesh::new("mirror_u_grid");
    grid(&mut m, 6, 4, |i, j| {
        let (x, y) = (i as f32 * 0.5 - 1.5, j as f32 * 0.5);
        (
            [x, y, 0.0],
            [0.0, 0.0, 1.0],
            [1.0 - x.abs() / 1.5, 1.0 - y / 2.0],
        )
    });
    m
}

/// A bent grid whose top half is a mirror image in v.
fn mirror_v_grid() -> Mesh {
    let mut m = Mesh::new("mirror_v_grid");
    grid(&mut m, 4, 6, |i, j| {
        let (x, y) = (i as f32 * 0.5, j as f32 * 0.5 - 1.5);
        (
            [x, y, 0.25 * x.sin()],
            [-0.25 * x.cos(), 0.0, 1.0],
            [x / 2.0, y.abs() / 1.5],
        )
    });
    m
}

/// Open cylinder with a seam, plus planar-mapped caps (fans about a centre vertex) that
/// have their own rim vertices.
fn cylinder() -> Mesh {
    let segments = 12u32;
    let mut m = Mesh::new("cylinder");
    let tau = 2.0 * std::f32::consts::PI;
    grid(&mut m, segments, 2, |s, j| {
        let phi = tau * s as f32 / segments as f32;
        let (x, z, y) = (phi.cos(), -phi.sin(), j as f32 - 1.0);
        (
            [x, y, z],
            [x, 0.0, z],
            [s as f32 / segments as f32, (1.0 - y) / 2.0],
        )
    });
    for y in [-1.0f32, 1.0] {
        let n = [0.0, y, 0.0];
        let centre = m.vertex([0.0, y, 0.0], n, [0.5, 0.5]);
        let rim: Vec<u32> = (0..segments)
            .map(|s| {
                let phi = tau * s as f32 / segments as f32;
                let (x, z) = (phi.cos(), -phi.sin());
                m.vertex([x, y, z], n, [0.5 + 0.5 * x, 0.5 + 0.5 * z])
            })
            .collect();
        for s in 0..segments as usize {
            m.triangle(centre, rim[s], rim[(s + 1) % segments as usize]);
        }
    }
    m
}

/// A bent 3 x 2 grid with degenerate triangles attached to it and beside it.
fn degenerate() -> Mesh {
    let mut m = Mesh::new("degenerate");
    let bend = |x: f32, y: f32| ([x, y, 0.15 * x * x], [-0.3 * x, 0.0, 1.0]);
    grid(&mut m, 3, 2, |i, j| {
        let (x, y) = (i as f32, j as f32);
        let (p, n) = bend(x, y);
        (p, n, [x / 3.0, 1.0 - y / 2.0])
    });
    let g = |i: u32, j: u32| j * 4 + i;
    let (g00, g10, g20, g30) = (g(0, 0), g(1, 0), g(2, 0), g(3, 0));
    let off_grid = |m: &mut Mesh, x: f32, y: f32, uv: [f32; 2]| {
        let (p, n) = bend(x, y);
        m.vertex(p, n, uv)
    };
    // Zero area in 3D: two corners at one position (MikkTSpace's "degenerate" triangle).
    // Its corners that match grid corners copy their tangents; the other keeps the default.
    let dup = off_grid(&mut m, 1.0, 0.0, [0.9, 0.9]);
    m.indices.extend([g00, g10, dup]);
    // Zero UV area: two corners share a uv. Joins the grid's groups through its edge.
    let below = off_grid(&mut m, 2.5, -0.7, [2.0 / 3.0, 1.0]);
    m.triangle(g20, below, g30);
    // Collinear uvs (all on v = 1), distinct.
    let along = off_grid(&mut m, 0.5, -0.6, [0.5 / 3.0, 1.0]);
    m.triangle(g00, along, g10);
    // Collinear positions with uv area: one of os and ot has no length.
    let z = [0.0, 0.0, 1.0];
    let l0 = m.vertex([0.0, -2.0, 0.0], z, [0.0, 0.0]);
    let l1 = m.vertex([1.0, -2.0, 0.0], z, [0.5, 0.5]);
    let l2 = m.vertex([2.0, -2.0, 0.0], z, [1.0, 0.0]);
    m.indices.extend([l0, l1, l2]);
    // Alone, no uv area, and a normal that MikkTSpace's default tangent (1, 0, 0) is not
    // perpendicular to.
    let tilt = [0.6, 0.0, 0.8];
    let a = m.vertex([4.0, 0.0, 0.0], tilt, [0.25, 0.25]);
    let b = m.vertex([5.0, 0.0, -0.75], tilt, [0.25, 0.25]);
    let c = m.vertex([4.0, 1.0, 0.0], tilt, [0.25, 0.25]);
    m.triangle(a, b, c);
    // Alone and a single point.
    let p = [6.0, 0.0, 0.0];
    let (d, e, f) = (
        m.vertex(p, z, [0.0, 0.0]),
        m.vertex(p, z, [1.0, 0.0]),
        m.vertex(p, z, [0.0, 1.0]),
    );
    m.indices.extend([d, e, f]);
    m
}

/// Every quad's uvs fold along its diagonal (b and d share a uv), so neighbouring triangles
/// alternate between mirrored and unmirrored around shared vertices.
fn folded_grid() -> Mesh {
    let mut m = Mesh::new("folded_grid");
    grid(&mut m, 4, 3, |i, j| {
        let (x, y) = (i as f32 * 0.5, j as f32 * 0.5);
        let p = [x, y, 0.3 * (x * 1.3).sin() * (y * 0.9).cos()];
        let dzdx = 0.3 * 1.3 * (x * 1.3).cos() * (y * 0.9).cos();
        let dzdy = -0.3 * 0.9 * (x * 1.3).sin() * (y * 0.9).sin();
        (
            p,
            [-dzdx, -dzdy, 1.0],
            [0.25 * (i + j) as f32, 0.5 * ((i + 4 - j) % 2) as f32],
        )
    });
    m
}

/// Seeded jitter of a grid's positions, normals and uvs (xorshift32, so the file is
/// repeatable on any machine).
fn perturbed_grid() -> Mesh {
    let mut state = 0x9E37_79B9u32;
    let mut next = move || {
        state ^= state << 13;
        state ^= state >> 17;
        state ^= state << 5;
        state as f32 / u32::MAX as f32 * 2.0 - 1.0 // [-1, 1]
    };
    let n = 8u32;
    let mut jitter = Vec::new();
    for _ in 0..(n + 1) * (n + 1) {
        jitter.push([next(), next(), next(), next(), next(), next(), next()]);
    }
    let mut m = Mesh::new("perturbed_grid");
    grid(&mut m, n, n, |i, j| {
        let r = jitter[(j * (n + 1) + i) as usize];
        let (x, y) = (i as f32 + 0.3 * r[0], j as f32 + 0.3 * r[1]);
        let p = [x, y, 0.4 * r[2]];
        let nrm = [0.3 * r[3], 0.3 * r[4], 1.0];
        (
            p,
            nrm,
            [
                (i as f32 + 0.35 * r[5]) / n as f32,
                1.0 - (j as f32 + 0.35 * r[6]) / n as f32,
            ],
        )
    });
    m
}

/// A bent grid with no shared vertices (as a glTF primitive without indices): MikkTSpace
/// welds the corners that agree in position, normal and uv.
fn unindexed_grid() -> Mesh {
    let mut shared = Mesh::new("unindexed_grid");
    grid(&mut shared, 4, 3, |i, j| {
        let (x, y) = (i as f32 * 0.5, j as f32 * 0.5);
        (
            [x, y, 0.2 * x * x],
            [-0.4 * x, 0.0, 1.0],
            [x / 2.0 + 0.15 * y * y, 1.0 - y / 1.5 + 0.1 * x * x],
        )
    });
    let mut m = Mesh::new("unindexed_grid");
    for &i in &shared.indices {
        let k = i as usize;
        m.positions.push(shared.positions[k]);
        m.normals.push(shared.normals[k]);
        m.uvs.push(shared.uvs[k]);
        m.indices.push(m.indices.len() as u32);
    }
    m
}

fn write_mesh(out: &mut Vec<u8>, mesh: &Mesh, tangents: &[[f32; 4]]) {
    let u32le = |out: &mut Vec<u8>, v: u32| out.extend(v.to_le_bytes());
    let f32le = |out: &mut Vec<u8>, v: &[f32]| v.iter().for_each(|x| out.extend(x.to_le_bytes()));
    u32le(out, mesh.name.len() as u32);
    out.extend(mesh.name.as_bytes());
    u32le(out, mesh.positions.len() as u32);
    u32le(out, mesh.indices.len() as u32);
    for k in 0..mesh.positions.len() {
        f32le(out, &mesh.positions[k]);
        f32le(out, &mesh.normals[k]);
        f32le(out, &mesh.uvs[k]);
    }
    mesh.indices.iter().for_each(|&i| u32le(out, i));
    tangents.iter().for_each(|t| f32le(out, t));
}

fn main() {
    let path = std::env::args()
        .nth(1)
        .expect("usage: mikktspace-reference OUT.bin");
    let meshes = [
        uv_sphere(),
        pole_fan("pole_fan", 96),
        pole_fan("pole_fan_large", 320),
        mirror_u_grid(),
        mirror_v_grid(),
        cylinder(),
        degenerate(),
        folded_grid(),
        perturbed_grid(),
        unindexed_grid(),
    ];
    let mut out = b"PTAN".to_vec();
    out.extend(1u32.to_le_bytes());
    out.extend((meshes.len() as u32).to_le_bytes());
    for mesh in &meshes {
        // NaN marks a corner the crate never wrote; the C++ test would fail on it.
        let mut corners = Corners {
            mesh,
            tangents: vec![[f32::NAN; 4]; mesh.indices.len()],
        };
        assert!(
            mikktspace::generate_tangents(&mut corners),
            "{}: mikktspace failed",
            mesh.name
        );
        write_mesh(&mut out, mesh, &corners.tangents);
        println!(
            "{:16} {:4} vertices {:4} triangles",
            mesh.name,
            mesh.positions.len(),
            mesh.indices.len() / 3
        );
    }
    std::fs::File::create(&path)
        .and_then(|mut f| f.write_all(&out))
        .expect("cannot write the output file");
    println!("{}: {} bytes", path, out.len());
}
