"""The Python module against the command line on the same scenes (the same
bytes after .write), and as a Python library: errors, Ctrl-C, the GIL,
array dtypes and layouts, progress, threads, zero keys."""
import os
import pathlib
import subprocess
import threading
import time
import _thread

import numpy as np
import pytest

import softvdb

CLI = os.environ["SOFTVDB_CLI"]
SCENES = os.environ["SOFTVDB_SCENES"]
PAIR = os.path.join(SCENES, "pair_positive.yaml")
LARGE = os.path.join(SCENES, "large.yaml")


def cli(*args):
    subprocess.run([CLI, *args, "-q"], check=True)


def same_bytes(a, b):
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def test_version():
    assert softvdb.__version__ == subprocess.run([CLI, "--version"], capture_output=True, text=True).stdout.split()[-1]


@pytest.mark.parametrize("ext", ["obj", "ply"])
def test_mesh_writes_the_command_lines_bytes(tmp_path, ext):
    scene = softvdb.read_scene(PAIR)
    mesh = softvdb.mesh(scene, voxel_size=0.5)
    mesh.write(str(tmp_path / ("py." + ext)))
    cli("mesh", PAIR, "--voxel-size", "0.5", "-o", str(tmp_path / ("cli." + ext)))
    assert same_bytes(tmp_path / ("py." + ext), tmp_path / ("cli." + ext))
    assert mesh.closed and mesh.volume > 0
    assert mesh.vertices.dtype == np.float32 and mesh.vertices.shape[1] == 3
    assert mesh.quads.dtype == np.uint32 and mesh.quads.max() < len(mesh.vertices)
    assert np.allclose(np.linalg.norm(mesh.normals, axis=1), 1.0, atol=1e-5)
    assert repr(mesh) == (f"softvdb.Mesh({len(mesh.vertices)} vertices, {len(mesh.triangles)} triangles, "
                          f"{len(mesh.quads)} quads, volume {mesh.volume:.6g}, closed)")


def test_render_writes_the_command_lines_bytes(tmp_path):
    scene = softvdb.read_scene(PAIR)
    image = softvdb.render(scene, resolution=(96, 54), samples=4, passes=["albedo", "AO", "cryptomatte"])
    image.write(str(tmp_path / "py.exr"))
    cli("render", PAIR, "--resolution", "96x54", "--samples", "4", "--passes", "albedo,AO,cryptomatte",
        "-o", str(tmp_path / "cli.exr"))
    assert same_bytes(tmp_path / "py.exr", tmp_path / "cli.exr")
    assert image.rgba.shape == (54, 96, 4) and image.z.shape == (54, 96) and image.n.shape == (54, 96, 3)
    assert 0.0 < image.rgba[..., 3].mean() < 1.0
    assert image.passes["albedo"].shape == (54, 96, 3)
    assert repr(image).startswith("softvdb.Image(96x54, passes albedo, AO")


def test_vdb_writes_the_command_lines_bytes(tmp_path):
    scene = softvdb.read_scene(PAIR)
    stats = softvdb.write_vdb(scene, str(tmp_path / "py.vdb"), grids=["field", "surface", "density"], voxel_size=0.5)
    cli("vdb", PAIR, "--voxel-size", "0.5", "--grids", "field,surface,density", "-o", str(tmp_path / "cli.vdb"))
    assert same_bytes(tmp_path / "py.vdb", tmp_path / "cli.vdb")
    assert stats["surface"] > 0 and stats["field"] > 0


def test_up_z_turns_the_mesh_and_matches_the_command_line(tmp_path):
    scene = softvdb.read_scene(PAIR)
    y_up = softvdb.mesh(scene, voxel_size=0.5)
    z_up = softvdb.mesh(scene, voxel_size=0.5, up="z")
    turned = np.stack([y_up.vertices[:, 0], -y_up.vertices[:, 2], y_up.vertices[:, 1]], axis=1)
    assert np.array_equal(z_up.vertices, turned)
    z_up.write(str(tmp_path / "py.ply"))
    cli("mesh", PAIR, "--voxel-size", "0.5", "--up", "z", "-o", str(tmp_path / "cli.ply"))
    assert same_bytes(tmp_path / "py.ply", tmp_path / "cli.ply")
    with pytest.raises(ValueError):
        softvdb.mesh(scene, up="x")


def test_the_scenes_export_mapping_is_the_default_and_up_overrides_it(tmp_path):
    text = (
        "voxel_size: 0.5\n"
        "keys: [{shape: sphere, center: [0, 0, 0], radius: 4}, {shape: sphere, center: [2, 3, 0], radius: 3}]\n"
        "camera: {position: [0, 2, 20], look_at: [0, 1, 0], resolution: [48, 32]}\n"
        "export: {up: z, velocity_unit: frame}\n"
    )
    path = tmp_path / "z.yaml"
    path.write_text(text)
    scene = softvdb.read_scene(str(path))
    assert "export: {up: z, velocity_unit: frame}" in scene.to_yaml()
    z_up = softvdb.mesh(scene)
    y_up = softvdb.mesh(scene, up="y")
    assert np.array_equal(z_up.vertices[:, 2], y_up.vertices[:, 1])
    z_up.write(str(tmp_path / "py.ply"))
    cli("mesh", str(path), "-o", str(tmp_path / "cli.ply"))
    assert same_bytes(tmp_path / "py.ply", tmp_path / "cli.ply")
    image = softvdb.render(scene, samples=2, passes=["P"])
    image.write(str(tmp_path / "py.exr"))
    cli("render", str(path), "--samples", "2", "--passes", "P", "-o", str(tmp_path / "cli.exr"))
    assert same_bytes(tmp_path / "py.exr", tmp_path / "cli.exr")
    y_image = softvdb.render(scene, samples=2, passes=["P"], up="y")
    assert np.array_equal(image.n[..., 2], y_image.n[..., 1])


def test_field_values_are_the_exact_field():
    key = softvdb.Key.sphere((0, 0, 0), 4.0, kernel="quartic")
    scene = softvdb.Scene([key])
    r = np.linspace(0, 5, 11)
    points = np.column_stack([r, np.zeros_like(r), np.zeros_like(r)])
    f = softvdb.field_values(scene, points)
    g2 = (r / 4.0) ** 2
    assert np.allclose(f, np.where(g2 < 1, (1 - g2) ** 2, 0.0), rtol=0, atol=1e-15)
    points[3, 1] = np.nan
    with pytest.raises(ValueError, match=r"points\[3\] is not finite"):
        softvdb.field_values(scene, points)


def test_from_dict_takes_numpy_values():
    d = {"magic": np.float64(0.5), "keys": [{"shape": "sphere", "center": np.array([1.0, 2.0, 3.0]), "radius": np.float32(2)}]}
    key = softvdb.Scene.from_dict(d).keys()[0]
    assert tuple(key.center) == (1.0, 2.0, 3.0) and tuple(key.axes) == (2.0, 2.0, 2.0)
    with pytest.raises(TypeError, match="cannot be a object"):
        softvdb.Scene.from_dict({"keys": [{"shape": "sphere", "center": object(), "radius": 1}]})


def test_info_of_a_scene_without_keys_has_no_bounds():
    assert softvdb.info(softvdb.Scene([]))["bounds"] is None
    assert softvdb.info(softvdb.Scene([softvdb.Key.sphere((1, 2, 3), 1.0)]))["bounds"][0][0] < 1


def test_particle_velocities_reach_the_mesh():
    grid = np.stack(np.meshgrid(*[np.arange(6) * 0.1] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    still = softvdb.mesh(softvdb.particles(grid, radius=0.05))
    assert still.velocities is None
    moving = softvdb.mesh(softvdb.particles(grid, radius=0.05, velocities=np.tile([0.5, 0.0, -2.0], (len(grid), 1))))
    assert np.allclose(moving.velocities, [0.5, 0.0, -2.0], atol=1e-5)
    assert np.array_equal(moving.vertices, still.vertices)


def test_particle_colours_reach_the_mesh_and_none_are_made_up():
    grid = np.stack(np.meshgrid(*[np.arange(6) * 0.1] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    assert softvdb.mesh(softvdb.particles(grid, radius=0.05)).colors is None
    tinted = softvdb.mesh(softvdb.particles(grid, radius=0.05, colors=np.tile([1.0, 0.5, 0.0], (len(grid), 1))))
    assert np.allclose(tinted.colors, [1.0, 0.5, 0.0], atol=1e-6)


def test_particle_anisotropy_flattens_a_jittered_layer_and_checks_its_parameters():
    rng = np.random.default_rng(11)
    grid = np.stack(np.meshgrid(*[np.arange(16) * 0.1] * 2, indexing="ij"), axis=-1).reshape(-1, 2)
    layer = np.column_stack([grid, np.zeros(len(grid))]) + rng.uniform(-0.02, 0.02, (len(grid), 3))
    spheres = softvdb.mesh(softvdb.particles(layer, radius=0.05))
    flat = softvdb.mesh(softvdb.particles(layer, radius=0.05, anisotropic=True))
    custom = softvdb.mesh(softvdb.particles(layer, radius=0.05, anisotropic={"max_ratio": 2.0, "smoothing": 0.5}))
    inner = lambda m: m.vertices[(np.abs(m.vertices[:, :2] - 0.75) < 0.4).all(axis=1)]
    # Thinner than the spheres' sheet, and the parameters change it.
    assert np.abs(inner(flat)[:, 2]).max() < 0.8 * np.abs(inner(spheres)[:, 2]).max()
    assert not np.array_equal(flat.vertices, custom.vertices)
    with pytest.raises(ValueError, match="anisotropic: the largest axis ratio"):
        softvdb.particles(layer, radius=0.05, anisotropic={"max_ratio": 0.5})
    with pytest.raises(ValueError, match="unknown parameter 'ratio'"):
        softvdb.particles(layer, radius=0.05, anisotropic={"ratio": 2})
    with pytest.raises(TypeError, match="anisotropic: min_neighbours must be an integer"):
        softvdb.particles(layer, radius=0.05, anisotropic={"min_neighbours": 25.0})
    with pytest.raises(TypeError, match="anisotropic: max_ratio must be a number"):
        softvdb.particles(layer, radius=0.05, anisotropic={"max_ratio": "4"})
    with pytest.raises(ValueError, match="neighbour radius must be between 0.01"):
        softvdb.particles(layer, radius=0.05, anisotropic={"neighbour_radius": 1e-200})
    with pytest.raises(TypeError, match="anisotropic must be"):
        softvdb.particles(layer, radius=0.05, anisotropic="yes")


def test_particles_take_float32_float64_and_strided_arrays():
    rng = np.random.default_rng(3)
    p64 = rng.random((3000, 3))
    p32 = p64.astype(np.float32)
    strided = np.zeros((3000, 6))
    strided[:, ::2] = p32  # a non-contiguous view of the same values
    points = rng.random((50, 3))
    values = [softvdb.field_values(softvdb.particles(p, radius=0.02), points)
              for p in (p32.astype(np.float64), p32, strided[:, ::2])]
    assert np.array_equal(values[0], values[1]) and np.array_equal(values[0], values[2])
    assert values[0].max() > 0.1


def test_particles_match_the_command_line(tmp_path):
    data = os.environ["SOFTVDB_PARTICLES"]
    vtk = os.path.join(data, "double_dam_break_frame_01_4732_particles.vtk")
    scene = softvdb.read_scene(vtk, particle_radius=0.025)
    softvdb.mesh(scene).write(str(tmp_path / "py.ply"))
    cli("mesh", vtk, "--particle-radius", "0.025", "-o", str(tmp_path / "cli.ply"))
    assert same_bytes(tmp_path / "py.ply", tmp_path / "cli.ply")
    # The other particle options, as the command line's.
    options = dict(particle_radius=0.025, support_radius=3.5, volume="rest", anisotropic=True)
    softvdb.mesh(softvdb.read_scene(vtk, **options)).write(str(tmp_path / "py_options.ply"))
    cli("mesh", vtk, "--particle-radius", "0.025", "--support-radius", "3.5", "--particle-volume", "rest",
        "--anisotropic", "-o", str(tmp_path / "cli_options.ply"))
    assert same_bytes(tmp_path / "py_options.ply", tmp_path / "cli_options.ply")
    assert not same_bytes(tmp_path / "py_options.ply", tmp_path / "py.ply")
    with pytest.raises(ValueError, match="volume must be"):
        softvdb.read_scene(vtk, particle_radius=0.025, volume="mass")


def test_a_scene_with_particle_sources_writes_and_reads_back(tmp_path):
    import shutil
    data = os.environ["SOFTVDB_PARTICLES"]
    shot = tmp_path / "shot"
    (shot / "sim").mkdir(parents=True)
    for n, frame in ((1, "01"), (2, "26")):
        shutil.copy(os.path.join(data, "double_dam_break_frame_%s_4732_particles.vtk" % frame),
                    shot / "sim" / ("fluid_%04d.vtk" % n))
    # A still source (relative to the scene's folder) and a sequence.
    for name, source in (("still", "sim/fluid_0002.vtk"), ("seq", "sim/fluid_####.vtk")):
        (shot / (name + ".yaml")).write_text(
            "magic: 0.6\nvoxel_size: 0.0125\nparticles:\n  - {file: %s, radius: 0.025, anisotropy: true}\n"
            "keys:\n  - {shape: sphere, center: [0, 0.3, 0], radius: 0.1}\n" % source)
        scene = softvdb.read_scene(str(shot / (name + ".yaml")))
        moved = tmp_path / (name + "_elsewhere.yaml")
        moved.write_text(scene.to_yaml())
        back = softvdb.read_scene(str(moved))
        assert back.frames == scene.frames and back.to_yaml() == scene.to_yaml()
        frame = scene.frames[-1]
        assert np.array_equal(softvdb.mesh(back, frame=frame).vertices, softvdb.mesh(scene, frame=frame).vertices)


def test_errors_are_python_exceptions(tmp_path):
    with pytest.raises(softvdb.ParseError) as e:
        softvdb.Scene.from_yaml("keys:\n  - {shape: sphere, center: [0, 0, 0], radius: -1}\n")
    assert (e.value.line, e.value.column, e.value.field) == (2, 48, "keys[0].radius")
    assert isinstance(e.value, ValueError) and isinstance(e.value, softvdb.Error)
    with pytest.raises(softvdb.IoError) as missing:
        softvdb.read_scene(str(tmp_path / "missing.yaml"))
    assert isinstance(missing.value, OSError)
    image = tmp_path / "frame.exr"
    image.write_bytes(b"\x76\x2f\x31\x01" + bytes(64))
    with pytest.raises(softvdb.ParseError, match="is an OpenEXR image, not a scene"):
        softvdb.read_scene(image)
    image.unlink()
    with pytest.raises(softvdb.InputError):
        softvdb.mesh(softvdb.read_scene(PAIR), voxel_size=-1)
    with pytest.raises(softvdb.IoError):
        softvdb.mesh(softvdb.read_scene(PAIR)).write(str(tmp_path / "no_folder" / "m.obj"))
    with pytest.raises(softvdb.MemoryLimitError) as m:
        softvdb.write_vdb(softvdb.read_scene(LARGE), str(tmp_path / "big.vdb"), voxel_size=0.001)
    assert isinstance(m.value, MemoryError)
    assert not any(tmp_path.iterdir()) or sorted(os.listdir(tmp_path)) == []
    with pytest.raises(ValueError):
        softvdb.particles(np.zeros((10, 2)), radius=0.1)


def test_writers_refuse_a_wrong_extension_and_the_scene_itself(tmp_path):
    # As the command line does: a writer never replaces its own scene, nor
    # names a file for another format than it writes.
    path = tmp_path / "s.yaml"
    with open(PAIR) as source:
        path.write_text(source.read())
    before = path.read_bytes()
    scene = softvdb.read_scene(str(path))
    with pytest.raises(softvdb.InputError, match="must be a .vdb file"):
        softvdb.write_vdb(scene, str(path), voxel_size=0.5)
    renamed = tmp_path / "s.vdb"
    os.link(path, renamed)  # the same file under a VDB's name
    with pytest.raises(softvdb.InputError, match="is an input of this run"):
        softvdb.write_vdb(scene, str(renamed), voxel_size=0.5)
    with pytest.raises(softvdb.InputError, match="must be an .exr file"):
        softvdb.render(scene, resolution=(16, 9), samples=1).write(str(tmp_path / "x.png"))
    with pytest.raises(softvdb.InputError, match="use a name ending in .obj or .ply"):
        softvdb.mesh(scene, voxel_size=0.5).write(str(tmp_path / "x.stl"))
    for name in ("s.ply", "s.exr"):
        os.link(path, tmp_path / name)
    with pytest.raises(softvdb.InputError, match="is an input of this run"):
        softvdb.mesh(scene, voxel_size=0.5).write(str(tmp_path / "s.ply"))
    with pytest.raises(softvdb.InputError, match="is an input of this run"):
        softvdb.render(scene, resolution=(16, 9), samples=1).write(str(tmp_path / "s.exr"))
    assert path.read_bytes() == before
    # A particle file is an input too: its mesh is written beside it, not over it.
    cloud = tmp_path / "cloud.ply"
    grid = np.stack(np.meshgrid(*[np.arange(4) * 0.1] * 3, indexing="ij"), axis=-1).reshape(-1, 3)
    softvdb.mesh(softvdb.particles(grid, radius=0.05)).write(str(cloud))
    particles = softvdb.read_scene(str(cloud), particle_radius=0.05)
    cloud_bytes = cloud.read_bytes()
    with pytest.raises(softvdb.InputError, match="is an input of this run"):
        softvdb.mesh(particles).write(str(cloud))
    assert cloud.read_bytes() == cloud_bytes


def test_ctrl_c_stops_a_long_mesh_and_leaves_no_file(tmp_path):
    scene = softvdb.read_scene(LARGE)
    threading.Timer(0.3, _thread.interrupt_main).start()
    start = time.monotonic()
    with pytest.raises(KeyboardInterrupt):
        softvdb.write_vdb(scene, str(tmp_path / "large.vdb"), voxel_size=0.06, grids=["field", "surface"])
    assert time.monotonic() - start < 3.0
    assert os.listdir(tmp_path) == []  # neither the file nor a temporary


def test_the_gil_is_released():
    scene = softvdb.read_scene(LARGE)
    ticks = []
    done = threading.Event()

    def count():
        while not done.is_set():
            ticks.append(1)
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    start = time.monotonic()
    softvdb.mesh(scene, voxel_size=0.25, threads=1)
    elapsed = time.monotonic() - start
    done.set()
    t.join()
    assert len(ticks) > 0.3 * elapsed / 0.001 * 0.5  # the other thread ran for most of it


def test_progress_and_threads():
    scene = softvdb.read_scene(PAIR)
    seen = []
    one = softvdb.mesh(scene, threads=1, progress=lambda stage, f: seen.append((stage, f)))
    two = softvdb.mesh(scene, threads=2)
    assert np.array_equal(one.vertices, two.vertices) and np.array_equal(one.quads, two.quads)
    stages = {s for s, _ in seen}
    assert {"rasterising", "meshing"} <= stages and all(0.0 <= f <= 1.0 for _, f in seen)


def test_scenes_from_dicts_and_yaml_read_back():
    scene = softvdb.Scene.from_dict({"magic": 0.4, "keys": [
        {"shape": "superellipsoid", "center": [0, 0, 0], "axes": [3, 2, 1], "n": 3.5, "id": "a"},
        {"shape": "sphere", "center": [2, 0, 0], "radius": 2, "sign": -1}]})
    again = softvdb.Scene.from_yaml(scene.to_yaml())
    assert [k.center for k in again.keys()] == [k.center for k in scene.keys()]
    assert again.keys()[0].id == "a" and again.keys()[1].sign == -1 and again.magic == 0.4


def test_a_particle_scene_reads_back_from_its_yaml(tmp_path):
    rng = np.random.default_rng(3)
    frame = tmp_path / "fluid.ply"
    points = rng.uniform(0, 0.3, (400, 3)).astype("<f4")
    frame.write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 400\nproperty float x\n"
                      b"property float y\nproperty float z\nend_header\n" + points.tobytes())
    (tmp_path / "s.yaml").write_text("voxel_size: 0.01\nmagic: 0.6\nparticles:\n  - {file: fluid.ply, radius: 0.02}\n")
    scene = softvdb.read_scene(tmp_path / "s.yaml")
    again = softvdb.Scene.from_yaml(scene.to_yaml())
    assert again.to_yaml() == scene.to_yaml() and len(again.keys()) == 400
    assert np.array_equal(softvdb.mesh(again).vertices, softvdb.mesh(scene).vertices)
    # A relative file is found from the source's folder.
    relative = softvdb.Scene.from_yaml("particles:\n  - {file: fluid.ply, radius: 0.02}\n", str(tmp_path / "t.yaml"))
    assert len(relative.keys()) == 400
    with pytest.raises(softvdb.ParseError, match=r"particles\[0\].file: frame 0: the particle file /.*/nope.ply does not exist"):
        softvdb.Scene.from_yaml("particles:\n  - {file: nope.ply, radius: 0.02}\n").keys()


def test_a_scene_keeps_its_particle_files_when_the_folder_changes(tmp_path, monkeypatch):
    grid = np.stack(np.meshgrid(*[np.arange(4) * 0.04] * 3, indexing="ij"), axis=-1).reshape(-1, 3).astype("<f4")
    (tmp_path / "fluid.ply").write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 64\nproperty float x\n"
                                         b"property float y\nproperty float z\nend_header\n" + grid.tobytes())
    monkeypatch.chdir(tmp_path)
    read = softvdb.read_scene("fluid.ply", particle_radius=0.02)
    text = softvdb.Scene.from_yaml("particles:\n  - {file: fluid.ply, radius: 0.02}\nvoxel_size: 0.01\n")
    monkeypatch.chdir("/")
    assert len(read.keys()) == 64 and len(text.keys()) == 64
    assert str(tmp_path / "fluid.ply") in read.to_yaml()


def test_values_a_scene_file_refuses_are_refused_from_python_too():
    with pytest.raises(ValueError, match="radius must be between 1e-06 and 1e\\+09, got 1e\\+10"):
        softvdb.Key.sphere((0, 0, 0), 1e10)
    with pytest.raises(ValueError, match="weight must be at most 1e\\+06"):
        softvdb.Key.sphere((0, 0, 0), 1, weight=1e7)
    with pytest.raises(ValueError, match="n must be between 0.01 and 100, got 1000"):
        softvdb.Key.superellipsoid((0, 0, 0), (1, 1, 1), n=1000)
    with pytest.raises(ValueError, match="color must be ≥ 0"):
        softvdb.Key.sphere((0, 0, 0), 1, color=(-1, 0, 0))
    with pytest.warns(UserWarning, match="look like 0–255 values"):
        softvdb.Key.sphere((0, 0, 0), 1, color=(255, 0, 0))
    points = np.zeros((2, 3))
    with pytest.raises(ValueError, match="particle 1 has 200 \\(0–255 values"):
        softvdb.particles(points, radius=0.1, colors=np.array([[0, 0, 0], [200, 30, 30]], np.uint8))
    with pytest.raises(ValueError, match="^radius must be between"):
        softvdb.particles(points, radius=-1)
    with pytest.raises(ValueError, match="particle_radius must be between"):
        softvdb.read_scene(PAIR, particle_radius=-1)
    with pytest.raises(ValueError, match="support_radius must be between"):
        softvdb.read_scene(PAIR, support_radius=0)
    with pytest.raises(softvdb.ParseError, match="is binary data, not a scene"):
        softvdb.Scene.from_yaml("keys: []\n\0")
    with pytest.raises(softvdb.ParseError, match="is larger than the 64 MiB a scene may be"):
        softvdb.Scene.from_yaml("#" * (65 << 20))
    with pytest.raises(ValueError, match="the grid 'surface' is given twice"):
        softvdb.write_vdb(softvdb.read_scene(PAIR), "/nonexistent/x.vdb", grids=["surface", "surface"])
    # Velocities of particles from arrays have no place in a scene file: an
    # error, not a scene that reads back still.
    moving = softvdb.particles(points, radius=0.1, velocities=np.ones((2, 3)))
    with pytest.raises(softvdb.InputError, match="cannot hold the particles' velocities"):
        moving.to_yaml()


def test_zero_keys_give_an_empty_mesh():
    mesh = softvdb.mesh(softvdb.Scene([]))
    assert mesh.vertices.shape == (0, 3) and mesh.triangles.shape == (0, 3) and mesh.volume == 0.0


def test_a_default_voxel_size_too_coarse_for_the_keys_is_a_warning(tmp_path):
    small = tmp_path / "small.yaml"
    small.write_text("keys:\n  - {shape: sphere, center: [0, 0, 0], radius: 0.1}\n")
    warnings = softvdb.read_scene(str(small)).warnings
    assert len(warnings) == 1 and "sets no voxel_size" in warnings[0] and "e.g. 0.013" in warnings[0]
    assert softvdb.read_scene(PAIR).warnings == []


def test_paths_arrays_and_argument_types(tmp_path):
    # os.PathLike paths; read-only result arrays (what .write writes is what was measured);
    # wrong types and out-of-range settings are Python's errors, named.
    scene = softvdb.read_scene(pathlib.Path(PAIR))
    mesh = softvdb.mesh(scene)
    mesh.write(tmp_path / "m.ply")
    assert (tmp_path / "m.ply").stat().st_size > 0
    with pytest.raises(ValueError):
        mesh.vertices[0, 0] = 1.0
    with pytest.raises(ValueError):
        mesh.quads[...] = 0
    copy = np.array(mesh.vertices)
    copy[0, 0] = 1.0
    with pytest.raises(TypeError, match="center must be 3 numbers"):
        softvdb.Key.sphere(None, 1.0)
    with pytest.raises(TypeError, match="center must be 3 numbers"):
        softvdb.Key.sphere(np.zeros((1, 3)), 1.0)
    with pytest.raises(TypeError, match="id must be a str"):
        softvdb.Key.sphere((0, 0, 0), 1.0, id=5)
    points = np.zeros((1, 3))
    for bad in (float("nan"), 0.0, -1.0, 1e-50):
        with pytest.raises(ValueError, match="magic must be between"):
            softvdb.particles(points, radius=0.05, magic=bad)
    with pytest.raises(ValueError, match="voxel_size must be between"):
        softvdb.particles(points, radius=0.05, voxel_size=0.0)
    with pytest.raises(ValueError, match="radius/2 by default"):
        softvdb.particles(points, radius=1e-5)
    turned = softvdb.Key.superellipsoid((0, 0, 0), (1, 2, 3), rotate=(0, 0, 90), id="t")
    r = np.array(turned.rotation)
    assert np.allclose(r, [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-15)
    assert "rotated" in repr(turned) and "id='t'" in repr(turned) and "kernel=quartic" in repr(turned)



def test_limits_and_render_overrides_are_keyword_arguments():
    # The command line's --max-memory, --max-rays, --voxel-size and --magic,
    # with messages that name the keyword arguments.
    scene = softvdb.read_scene(PAIR)
    with pytest.raises(softvdb.MemoryLimitError, match="max_memory="):
        softvdb.mesh(scene, voxel_size=0.01, max_memory=1e-6)
    with pytest.raises(softvdb.InputError, match="max_rays="):
        softvdb.render(scene, resolution=(32, 18), max_rays=10)
    with pytest.raises(ValueError, match="max_memory"):
        softvdb.mesh(scene, max_memory=-1)
    with pytest.raises(ValueError, match="one pass's name"):
        softvdb.render(scene, resolution=(32, 18), passes=[""])
    a = softvdb.render(scene, resolution=(32, 18), magic=0.5, voxel_size=0.5, surface="mesh")
    b = softvdb.render(scene, resolution=(32, 18), magic=0.3, voxel_size=0.5, surface="mesh")
    assert not np.array_equal(a.rgba, b.rgba)
