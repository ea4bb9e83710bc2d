"""Writes the small test scenes of this folder: variations of cornell.json (glass, mirror, depth of
field, an orthographic camera, an OBJ mesh, sixteen materials) and an environment-lit scene, with the OBJ and EXR they use. Run from anywhere:
python scenes/make_scenes.py. The files it writes are committed; rerunning reproduces them."""
import json
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))


def icosphere(subdivisions=2):
    """A unit-diameter geodesic sphere with per-corner smooth normals."""
    t = (1 + 5 ** 0.5) / 2
    v = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t), (0, -1, -t), (0, 1, -t),
         (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    f = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4), (11, 10, 2), (10, 7, 6),
         (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8), (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10),
         (8, 6, 7), (9, 8, 1)]
    verts = [np.array(p, float) / np.linalg.norm(p) for p in v]
    for _ in range(subdivisions):
        cache, faces = {}, []

        def mid(a, b):
            key = (min(a, b), max(a, b))
            if key not in cache:
                m = verts[a] + verts[b]
                verts.append(m / np.linalg.norm(m))
                cache[key] = len(verts) - 1
            return cache[key]
        for a, b, c in f:
            ab, bc, ca = mid(a, b), mid(b, c), mid(c, a)
            faces += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        f = faces
    return 0.5 * np.array(verts), np.array(f)


def write_obj(path, positions, faces):
    with open(path, "w") as out:
        out.write("# geodesic sphere written by scenes/make_scenes.py\n")
        out.writelines(f"v {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in positions)
        out.writelines(f"vn {x:.9g} {y:.9g} {z:.9g}\n" for x, y, z in 2 * positions)
        out.writelines(f"f {a + 1}//{a + 1} {b + 1}//{b + 1} {c + 1}//{c + 1}\n" for a, b, c in faces)


def sky(width=128, height=64):
    """A blue gradient sky over a grey ground, with a small bright sun."""
    rows = (np.arange(height) + 0.5) / height  # 0 at the top
    elevation = (0.5 - rows) * np.pi
    img = np.zeros((height, width, 3), np.float32)
    up = np.clip(np.sin(elevation), 0, 1)[:, None]
    img[:] = np.where(elevation[:, None, None] > 0, (0.3 + 0.7 * (1 - up))[..., None] * np.array([0.4, 0.6, 1.0]),
                      np.array([0.3, 0.28, 0.25]))[:, :1, :]
    img[height // 4 - 2:height // 4 + 2, width // 3 - 2:width // 3 + 2] = (200.0, 180.0, 150.0)
    return img


def main():
    import OpenEXR
    base = json.load(open(os.path.join(HERE, "cornell.json")))
    os.makedirs(os.path.join(HERE, "meshes"), exist_ok=True)
    write_obj(os.path.join(HERE, "meshes", "icosphere.obj"), *icosphere())
    img = sky()
    rgba = np.concatenate([img, np.ones(img.shape[:2] + (1,), np.float32)], axis=-1)
    OpenEXR.File({"compression": OpenEXR.ZIP_COMPRESSION, "type": OpenEXR.scanlineimage},
                 {"RGBA": rgba}).write(os.path.join(HERE, "sky.exr"))

    def variant(name, materials, objects, camera=None, extra=None):
        scene = json.loads(json.dumps(base))
        scene["Materials"].update(materials)
        scene["Objects"] = base["Objects"][:6] + objects
        scene["Camera"].update({"RES": [400, 400], "ITERATIONS": 256, "FILE": name}, **(camera or {}))
        if "ORTHO_HEIGHT" in scene["Camera"]:
            del scene["Camera"]["FOVY"]
        scene.update(extra or {})
        with open(os.path.join(HERE, name + ".json"), "w") as out:
            json.dump(scene, out, indent=2)

    sphere = {"TYPE": "sphere", "ROTAT": [0, 0, 0]}
    variant("glass", {"glass": {"TYPE": "Refractive", "RGB": [1, 1, 1], "SPECRGB": [1, 1, 1], "IOR": 1.5}},
            [dict(sphere, MATERIAL="glass", TRANS=[-1.5, 2, 0], SCALE=[3.5, 3.5, 3.5]),
             dict(sphere, MATERIAL="diffuse_red", TRANS=[2.2, 1.2, -2], SCALE=[2.4, 2.4, 2.4])])
    variant("mirror", {"mirror": {"TYPE": "Specular", "RGB": [0.9, 0.9, 0.9], "SPECRGB": [0.9, 0.9, 0.9]}},
            [dict(sphere, MATERIAL="mirror", TRANS=[-1.8, 2, -1], SCALE=[3.5, 3.5, 3.5]),
             {"TYPE": "cube", "MATERIAL": "mirror", "TRANS": [2, 1.5, 0], "ROTAT": [0, 30, 0], "SCALE": [2.5, 3, 2.5]}])
    variant("dof", {},
            [dict(sphere, MATERIAL=m, TRANS=[-3 + 2 * k, 1, 3 - 3 * k], SCALE=[1.6, 1.6, 1.6])
             for k, m in enumerate(["diffuse_red", "diffuse_white", "diffuse_green", "diffuse_white"])],
            camera={"LENSRADIUS": 0.35, "FOCALDISTANCE": 10.5})
    # The same spheres through an orthographic camera 10.5 units high: they keep their size with depth.
    variant("ortho", {},
            [dict(sphere, MATERIAL=m, TRANS=[-3 + 2 * k, 1, 3 - 3 * k], SCALE=[1.6, 1.6, 1.6])
             for k, m in enumerate(["diffuse_red", "diffuse_white", "diffuse_green", "diffuse_white"])],
            camera={"ORTHO_HEIGHT": 10.5})
    variant("mesh", {"blue": {"TYPE": "Diffuse", "RGB": [0.3, 0.4, 0.9]}},
            [{"TYPE": "mesh", "FILE": "meshes/icosphere.obj", "MATERIAL": "blue", "TRANS": [0, 3, 0],
              "ROTAT": [20, 30, 0], "SCALE": [5, 5, 5]}])
    # Sixteen materials of every kind on a 4 x 4 wall of spheres: the scene where sorting paths by
    # material (or queues per material) could pay, which the few-material scenes cannot show.
    kinds = {
        "m_red": {"TYPE": "Diffuse", "RGB": [0.8, 0.2, 0.2]},
        "m_blue": {"TYPE": "Diffuse", "RGB": [0.2, 0.3, 0.8]},
        "m_mirror": {"TYPE": "Specular", "RGB": [0.9, 0.9, 0.9]},
        "m_glass": {"TYPE": "Refractive", "RGB": [1, 1, 1], "SPECRGB": [1, 1, 1], "IOR": 1.5},
        "m_diamond": {"TYPE": "Refractive", "RGB": [1, 1, 1], "SPECRGB": [1, 1, 1], "IOR": 2.42},
        "m_plastic_shiny": {"TYPE": "Principled", "RGB": [0.2, 0.7, 0.3], "ROUGHNESS": 0.1},
        "m_plastic_rough": {"TYPE": "Principled", "RGB": [0.8, 0.6, 0.2], "ROUGHNESS": 0.6},
        "m_gold": {"TYPE": "Principled", "RGB": [1.0, 0.77, 0.34], "METALLIC": 1.0, "ROUGHNESS": 0.2},
        "m_steel": {"TYPE": "Principled", "RGB": [0.6, 0.6, 0.62], "METALLIC": 1.0, "ROUGHNESS": 0.5},
        "m_copper": {"TYPE": "Principled", "RGB": [0.95, 0.64, 0.54], "METALLIC": 1.0, "ROUGHNESS": 0.05},
        "m_frosted": {"TYPE": "Principled", "RGB": [0.9, 0.95, 1.0], "TRANSMISSION": 1.0, "ROUGHNESS": 0.3},
        "m_tinted_glass": {"TYPE": "Principled", "RGB": [0.5, 0.8, 0.9], "TRANSMISSION": 1.0, "ROUGHNESS": 0.0},
        "m_half_metal": {"TYPE": "Principled", "RGB": [0.7, 0.3, 0.7], "METALLIC": 0.5, "ROUGHNESS": 0.3},
        "m_white": {"TYPE": "Diffuse", "RGB": [0.9, 0.9, 0.9]},
        "m_glow": {"TYPE": "Emitting", "RGB": [1.0, 0.6, 0.3], "EMITTANCE": 2.0},
        "m_satin": {"TYPE": "Principled", "RGB": [0.3, 0.3, 0.9], "ROUGHNESS": 0.35, "IOR": 1.8},
    }
    variant("materials", kinds,
            [dict(sphere, MATERIAL=m, TRANS=[-3.3 + 2.2 * (k % 4), 1.3 + 2.2 * (k // 4), -1],
                  SCALE=[2, 2, 2]) for k, m in enumerate(kinds)])
    # The Cornell walls lit by lamps only (no emissive box): a soft-falloff bulb near the red wall, a
    # spot from the ceiling and a rectangular panel; rough Principled and metal spheres.
    lamps = {
        "Materials": {**{k: v for k, v in base["Materials"].items() if k != "light"},
                      "rough_plastic": {"TYPE": "Principled", "RGB": [0.8, 0.7, 0.3], "ROUGHNESS": 0.4},
                      "rough_metal": {"TYPE": "Principled", "RGB": [0.9, 0.9, 0.95], "METALLIC": 1.0,
                                      "ROUGHNESS": 0.25}},
        "Camera": dict(base["Camera"], RES=[400, 400], ITERATIONS=256, FILE="lamp_room"),
        "Objects": base["Objects"][1:6] + [
            dict(sphere, MATERIAL="rough_plastic", TRANS=[-1.8, 1.5, -1], SCALE=[3, 3, 3]),
            dict(sphere, MATERIAL="rough_metal", TRANS=[2, 1.5, 0.5], SCALE=[3, 3, 3])],
        "Lights": [
            {"NAME": "bulb", "TYPE": "point", "POSITION": [-4, 7, 1], "POWER": 200, "RADIUS": 0.4, "SOFT_FALLOFF": True},
            {"NAME": "spot", "TYPE": "spot", "POSITION": [2, 9.5, 2], "DIRECTION": [0, -1, 0], "POWER": 300,
             "SPOT_ANGLE": 50, "SPOT_BLEND": 0.3, "RADIUS": 0.1},
            {"NAME": "panel", "TYPE": "rectangle", "POSITION": [0, 9.9, -3], "DIRECTION": [0, -1, 0], "POWER": 100,
             "SIZE": [3, 1]}],
    }
    with open(os.path.join(HERE, "lamp_room.json"), "w") as out:
        json.dump(lamps, out, indent=2)
    env = {
        "Materials": {"ground": {"TYPE": "Diffuse", "RGB": [0.7, 0.7, 0.7]},
                      "chrome": {"TYPE": "Specular", "RGB": [0.95, 0.95, 0.95]},
                      "clay": {"TYPE": "Diffuse", "RGB": [0.8, 0.5, 0.3]},
                      "glass": {"TYPE": "Refractive", "RGB": [1, 1, 1], "IOR": 1.5}},
        "Camera": {"RES": [400, 300], "FOVY": 20, "ITERATIONS": 256, "DEPTH": 8, "FILE": "environment",
                   "EYE": [0, 2, 9], "LOOKAT": [0, 0.7, 0], "UP": [0, 1, 0]},
        "Objects": [{"TYPE": "cube", "MATERIAL": "ground", "TRANS": [0, -0.05, 0], "ROTAT": [0, 0, 0],
                     "SCALE": [20, 0.1, 20]}] +
                   [dict(sphere, MATERIAL=m, TRANS=[-2.2 + 2.2 * k, 0.9, 0], SCALE=[1.8, 1.8, 1.8])
                    for k, m in enumerate(["clay", "chrome", "glass"])],
        "EnvMap": {"TEXTURE": "sky.exr", "STRENGTH": 1.0, "ROTAT": [0, 0, 0]},
    }
    with open(os.path.join(HERE, "environment.json"), "w") as out:
        json.dump(env, out, indent=2)


if __name__ == "__main__":
    main()
