"""Prints the README's settings table from the one table of settings (core settings.h, read through
cudapt.settings); tests/test_readme.py checks that the README holds exactly this."""
from cudapt.settings import SETTINGS


def default_text(setting) -> str:
    if setting.kind is bool:
        return "on" if setting.default else "off"
    if setting.kind is float:
        return f"{setting.default:.7g}"
    return str(setting.default)


def table() -> str:
    rows = ["| setting (RenderSettings, `scene.cudapt`, JSON `cudapt.settings`) | CLI | default | what it trades |",
            "| --- | --- | --- | --- |"]
    rows += [f"| `{s.name}` | `{s.flag}` | {default_text(s)} | {s.help} |" for s in SETTINGS]
    return "\n".join(rows)


if __name__ == "__main__":
    print(table())
