"""Fig. 2a's Table 1 ratio with both integrators, interleaved (never a CI test).

    /usr/bin/python3 bench/table1.py --scenes fig2a --no-cycles --no-blender-command --csv /tmp/t1.csv  # dumps
    PYTHONPATH=build/python /usr/bin/python3 bench/fig2a_integrators.py [runs]

Renders the dumped Fig. 2a with and without the insect, hybrid and rgb, path and Whitted, all
configurations interleaved, median of `runs`; prints hybrid with insect / rgb without insect.
"""
import pathlib
import statistics
import sys
import time
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import morpho_core, scene_io
dumps = pathlib.Path(__file__).resolve().parents[1] / 'build' / 'bench' / 'dumps'
data = {k: scene_io.load_scene_data(dumps / f'{k}.npz')[0] for k in ('fig2a', 'fig2a_no_insect')}
times = {}
for run in range(int(sys.argv[1]) if len(sys.argv) > 1 else 3):
    for integrator in ('path', 'whitted'):
        for name, d in data.items():
            for mode in ('hybrid', 'rgb'):
                s = dict(d.settings); s.pop('spectral_exr', None); s.update(mode=mode, integrator=integrator)
                scene = scene_io.build_core_scene(morpho_core, d)
                t = time.perf_counter(); r = scene.render(s); dt = time.perf_counter() - t
                times.setdefault((integrator, name, mode), []).append(dt)
for k, v in sorted(times.items()): print(k, round(statistics.median(v), 3))
for integrator in ('path', 'whitted'):
    m = lambda n, mode: statistics.median(times[(integrator, n, mode)])
    print(integrator, 'hybrid with insect / rgb without = %.3f' % (m('fig2a', 'hybrid') / m('fig2a_no_insect', 'rgb')),
          ' hybrid with / rgb with = %.3f' % (m('fig2a', 'hybrid') / m('fig2a', 'rgb')))
