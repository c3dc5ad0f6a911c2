// SPDX-License-Identifier: GPL-2.0-only
// MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
// The explorer's measured figures: frames per second delivered to a page for a 2d scene of
// about 5,000 particles, and the simulation's steps per second with the page attached against
// without, in the same run on the same server.  Writes doc/explorer.md and
// doc/figures/explorer.png.   Run: make explorer-bench (or node bench/explorer/measure.mjs).

import { spawn } from "node:child_process";
import { mkdtempSync, writeFileSync } from "node:fs";
import { createRequire } from "node:module";
import { tmpdir, cpus } from "node:os";
import path from "node:path";
import { fileURLToPath } from "node:url";

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, "..", "..");
const require = createRequire(path.join(root, "unittest", "browser", "package.json"));
const { chromium } = require("playwright-core");
const PARTICLES = Number(process.env.PARTICLES || 5000);
const WINDOW = Number(process.env.WINDOW || 5);        // seconds per measurement
const ROUNDS = Number(process.env.ROUNDS || 3);
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));

const workdir = mkdtempSync(path.join(tmpdir(), "explorer-bench-"));
const server = spawn("/usr/bin/python3", ["-m", "meso_luciani.explorer", "--port", "0", "--time-scale", "0",
                                          "--particles", String(PARTICLES), "--workdir", workdir],
                     { env: { ...process.env, PYTHONPATH: path.join(root, "python") },
                       stdio: ["ignore", "pipe", "inherit"] });
const [url, token] = await new Promise((resolve) => {
  let text = "";
  server.stdout.on("data", (chunk) => {
    text += chunk;
    const match = text.match(/(http:\/\/127\.0\.0\.1:\d+\/)\?token=([\w-]+)/);
    if (match) resolve([match[1], match[2]]);
  });
});
const state = async () => (await fetch(`${url}api/state?token=${token}`)).json();

// steps/s over a window, from the worker's step counter
async function stepsPerSecond(seconds) {
  const a = await state();
  const t0 = performance.now();
  await sleep(seconds * 1000);
  const b = await state();
  return { rate: (b.status.steps - a.status.steps) / ((performance.now() - t0) / 1000),
           frames: b.frames_sent - a.frames_sent, state: b };
}

await sleep(3000);                                        // the scene is up and settling
const browser = await chromium.launch({
  executablePath: "/usr/bin/chromium", headless: true,
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync"],
});
// alternate windows without and with the page, so that the machine's own noise falls on both
const without = [], withPage = [];
let attached, pageFps = 0;
for (let round = 0; round < ROUNDS; round++) {
  without.push((await stepsPerSecond(WINDOW)).rate);
  const page = await browser.newPage({ viewport: { width: 1400, height: 760 } });
  await page.goto(`${url}?token=${token}`);
  await sleep(2000);
  attached = await stepsPerSecond(WINDOW);
  withPage.push(attached.rate);
  pageFps = await page.evaluate(() => {
    const m = document.getElementById("status").textContent.match(/(\d+) frames\/s/);
    return m ? Number(m[1]) : 0;
  });
  if (round === ROUNDS - 1)
    await page.screenshot({ path: path.join(root, "doc", "figures", "explorer.png") });
  await page.close();
  await sleep(1000);
}
without.push((await stepsPerSecond(WINDOW)).rate);
await browser.close();
server.kill("SIGINT");

const mean = (v) => v.reduce((a, b) => a + b, 0) / v.length;
const alone = mean(without);
const atoms = attached.state.status.atoms;
const delivered = attached.frames / WINDOW;
const ratio = mean(withPage) / alone;
const result = { atoms, without, with_page: withPage, ratio, frames_delivered_per_s: delivered,
                 page_fps: pageFps, cores: cpus().length };
console.log(JSON.stringify(result, null, 1));

const f = (v, d = 0) => v.toFixed(d);
writeFileSync(path.join(root, "doc", "explorer.md"), `# The live parameter explorer

\`PYTHONPATH=python /usr/bin/python3 -m meso_luciani.explorer\` starts a local server on
127.0.0.1 (it prints its URL and opens nothing).  In the page you pick a scene, the short 2d
form of one of the examples: the granular column, the pour on the ground, fluid to granular,
the paste extrusion or the Kelvin-Helmholtz shear layer.  Then you watch it move, and change
K, Z, De, Dv, the ambient viscosity, gravity and the time step while it runs.  The changes
are re-issued \`pair_coeff\`, \`fix gravity\`, \`fix viscous\` and \`timestep\` commands,
with no restart.

![the explorer with a ${atoms}-particle granular column](figures/explorer.png)

- **Advice.**  The page shows the two-body critical time step for the current K and Z, and
  "Use the advised time step" sets dt to a fifth of it.
- **The map.**  The behaviour map of \`examples/behaviour-map\` (its CSV) is drawn as a grid of
  its zones.  A click sets K and Dv = Rs De of that cell, and a ring marks where the
  parameters are.
- **Recording.**  "Record" writes the next 100 frames as PNG files (\`write_dump image\`) into
  \`explorer-output/recordings/<name>\` under the directory the server was started from (or
  \`--workdir\`).  The page names the folder.
- **When it blows up.**  The simulation runs in a worker process, because Debian's LAMMPS ends
  its process on any error.  When particles are lost or positions become NaN, the page says
  why, in words: "The time step is too large for K = ...: dt = ..., but the stability limit
  is dt_c = ...".  The scene then restarts with its own parameters.  A worker that LAMMPS
  stopped, or that was killed, is restarted the same way, and the page shows the ERROR line
  from its log.
- **Bad input.**  Everything the page sends is checked before it reaches LAMMPS.  Numbers must
  be finite and in range, scene names and folder names come from fixed sets, and at most
  about 40 messages a second are taken (\`meso_luciani/explorer/protocol.py\`).  The server
  binds to 127.0.0.1 only.

## Measured

\`make explorer-bench\` (\`bench/explorer/measure.mjs\`) runs the granular column with
${atoms} particles and no limit on its speed (\`--time-scale 0\`).  It measures the worker's
steps per second in ${WINDOW} s windows, alternately without a page and with the page open in
headless chromium, ${ROUNDS} times each plus a last window without.  Everything runs in one run,
on a ${result.cores}-core machine shared by the server, the worker and chromium.

| | steps/s, window by window | mean |
|---|---|---|
| no page | ${without.map((v) => f(v)).join(", ")} | ${f(alone)} |
| page attached | ${withPage.map((v) => f(v)).join(", ")} | ${f(mean(withPage))} |
| **ratio attached / no page** | | **${f(ratio, 2)}** (target >= 0.9) |

While attached, the server delivered **${f(delivered, 1)} frames per second** of ${atoms}
particles (positions and colours, binary over the websocket), and the page counted
${pageFps} frames drawn in its last second.

Tests: \`unittest/browser/explorer_e2e.mjs\` (ctest \`browser_explorer\`: chromium through
playwright-core; it picks the column, watches the canvas move, lowers K and sees the heap
flatten, provokes a blow-up and sees the explanation and the restart) and
\`unittest/python/test_explorer.py\` (validation, loopback-only binding, worker restart after
a kill, framing, a flood of messages and an oversized one).
`);
process.exit(0);
