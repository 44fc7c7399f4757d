"""Package the Blender add-on: copy python_addon/morpho plus the compiled morpho_core module and
its OpenImageIO plugin (libmorpho_oiio.so, loaded beside the module on first use) into
<out-dir>/morpho and zip it, so Blender's Install... takes the zip as it is."""
import argparse
import pathlib
import shutil
import zipfile


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--source", required=True, type=pathlib.Path)
    parser.add_argument("--module", required=True, type=pathlib.Path)
    parser.add_argument("--plugin", action="append", default=[], type=pathlib.Path,
                        help="a shared library the module loads from its own folder")
    parser.add_argument("--out-dir", required=True, type=pathlib.Path)
    parser.add_argument("--zip", required=True, type=pathlib.Path)
    args = parser.parse_args()

    target = args.out_dir / "morpho"
    if target.exists():
        shutil.rmtree(target)
    shutil.copytree(args.source, target, ignore=shutil.ignore_patterns("__pycache__", "*.pyc", "*.so"))
    for path in [args.module, *args.plugin]:
        shutil.copy2(path, target / path.name)

    args.zip.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.zip.with_suffix(".zip.tmp")
    with zipfile.ZipFile(tmp, "w", zipfile.ZIP_DEFLATED) as archive:
        for path in sorted(target.rglob("*")):
            if path.is_file():
                archive.write(path, path.relative_to(args.out_dir))
    tmp.replace(args.zip)


if __name__ == "__main__":
    main()
