// SPDX-License-Identifier: GPL-2.0-only
// MESO-LUCIANI package for LAMMPS (the MESO-LUCIANI project)
// The explorer's measured figures: frames per second delivered to a page for a 2d scene of
// about 5,000 particles, and the simulation's steps per second with the page attached against
// without, in the same run on the same server.  Writes doc/explorer.md and
// doc/figures/explorer.png.   Run: make explorer-bench (or node bench/explorer/measure.mjs).

import { spawn } from "node:child_process";
import { mkdtempSync, readFileSync, writeFileSync } from "node:fs";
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
const server = spawn("/usr/bin/python3", ["-m", "meso_luciani.explorer", "--port", "0", "--time-scale", "0", "--run-unwatched",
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
// Only the measured section of doc/explorer.md is written here; the rest of the page is prose.
const page = path.join(root, "doc", "explorer.md");
const measured = `<!-- measured: written by bench/explorer/measure.mjs (make explorer-bench) -->
## Measured

\`make explorer-bench\` (\`bench/explorer/measure.mjs\`) runs the granular column with
${atoms} particles and no limit on its speed (\`--time-scale 0\`, \`--run-unwatched\`).  It
measures the worker's steps per second in ${WINDOW} s windows, alternately without a page and
with the page open in headless chromium, ${ROUNDS} times each plus a last window without.
Everything runs in one run, on a ${result.cores}-core machine shared by the server, the worker
and chromium.

| | steps/s, window by window | mean |
|---|---|---|
| no page | ${without.map((v) => f(v)).join(", ")} | ${f(alone)} |
| page attached | ${withPage.map((v) => f(v)).join(", ")} | ${f(mean(withPage))} |
| **ratio attached / no page** | | **${f(ratio, 2)}** (target >= 0.9) |

While attached, the server delivered **${f(delivered, 1)} frames per second** of ${atoms}
particles (positions and colours, binary over the websocket), and the page counted
${pageFps} frames drawn in its last second.
<!-- /measured -->
`;
writeFileSync(page, readFileSync(page, "utf8").replace(
  /<!-- measured:[\s\S]*?<!-- \/measured -->\n/, () => measured));
process.exit(0);
