"""cudapt inside Blender: the render engine, its settings and panels. Importing this package needs bpy;
`import cudapt; cudapt.register()` registers everything in a running Blender (or the bpy module)."""
from . import engine, operators, properties, ui

_modules = (properties, engine, ui, operators)


def register():
    for m in _modules:
        m.register()


def unregister():
    for m in reversed(_modules):
        m.unregister()
