// The live view in a real browser (ctest label `browser`, run by run_browser_test.sh): starts a
// real-time `tasksync run --status-port 0`, opens the coordinator's page in Debian's chromium
// (headless, through playwright-core), and checks that the arms are drawn and move; then the
// same of the run's replay page (tasksync report's replay.html). With
// --measure it also reports the page's update rate (no timing assertions: docs/live-view.md).
// With --drag X,Y (a scenario with an operator) it drags the leader's ring to (X, Y) with the
// mouse, holds it, lets go, and checks from operator.csv and timeseries.csv that the leader
// received the target and went there, and that every follower went there with it; in force
// mode, that the pointer's spring pulled the leader off its Xd toward the pointer.
//
// node live_view_test.mjs --tasksync BIN --scenario FILE --out DIR [--set key=value]...
//                         [--clock realtime|virtual] [--timeout SECONDS]
//                         [--screenshot FILE] [--measure SECONDS] [--drag X,Y]
// (with --drag, a second screenshot FILE-held.png 3 s into the hold)
import { execFileSync, spawn } from "node:child_process";
import { readFileSync } from "node:fs";
import { fileURLToPath, pathToFileURL } from "node:url";
import { chromium } from "playwright-core";

const args = { set: [], clock: "realtime" };
for (let k = 2; k < process.argv.length; k += 2) {
  const key = process.argv[k].replace(/^--/, ""), value = process.argv[k + 1];
  if (key === "set") args.set.push(value); else args[key] = value;
}
for (const required of ["tasksync", "scenario", "out"]) {
  if (!args[required]) { console.error(`live_view_test: --${required} is required`); process.exit(2); }
}

/// The operator of the run, as its scene.json names it: {agent, mode, ...}.
function operatorOfRun() {
  return JSON.parse(readFileSync(`${args.out}/scene.json`, "utf8")).operator;
}

function fail(message) {
  console.error(`live_view_test: FAIL: ${message}`);
  process.exitCode = 1;
}

// The browser first: it may take longer to start than a short run lasts. Flags from the
// machine notes: no background networking on a closed network.
const browser = await chromium.launch({
  executablePath: process.env.CHROMIUM || "/usr/bin/chromium",
  args: ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run", "--disable-background-networking",
    "--disable-component-update", "--disable-sync"],
});
const page = await browser.newPage({ viewport: { width: 1100, height: 700 } });
page.on("pageerror", e => fail(`page error: ${e.message}`));

// The run (real time unless told), on any free status port, which the coordinator prints.
const run = spawn(args.tasksync, ["run", args.scenario, "--clock", args.clock, "--status-port", "0",
  "--out", args.out, ...args.set.flatMap(s => ["--set", s]), ...(args.timeout ? ["--timeout", args.timeout] : [])],
  { stdio: ["ignore", "inherit", "pipe"] });
let stderr = "";
const port = await new Promise((resolve, reject) => {
  run.stderr.on("data", chunk => {
    process.stderr.write(chunk);
    stderr += chunk;
    const m = /live view at http:\/\/127\.0\.0\.1:(\d+)\//.exec(stderr);
    if (m) resolve(Number(m[1]));
  });
  run.on("exit", code => reject(new Error(`tasksync run exited (${code}) before serving the live view`)));
});
const runExit = new Promise(resolve => run.on("exit", code => resolve(code)));

/// page.waitForFunction, saying on failure what the page had seen.
async function waitFor(predicate, arg, timeout = 600000) {
  try {
    await page.waitForFunction(predicate, arg, { timeout });
  } catch (e) {
    const seen = await page.evaluate(() => JSON.stringify({ ...window.liveStats, frameTimes: undefined })).catch(() => "?");
    throw new Error(`${e.message}\npage's liveStats: ${seen}`);
  }
}

await page.goto(`http://127.0.0.1:${port}/`);
await waitFor(() => window.liveStats.draws > 0 && window.liveStats.lastT > 0.5, null);

// What the canvas shows: a fingerprint of its pixels and how many are not background.
const canvasPixels = () => page.evaluate(() => {
  const c = document.getElementById("canvas");
  const data = c.getContext("2d").getImageData(0, 0, c.width, c.height).data;
  let inked = 0, hash = 0;
  for (let k = 0; k < data.length; k += 4) {
    if (data[k + 3] > 0) { inked++; hash = (hash * 31 + data[k] + 7 * data[k + 1] + 13 * data[k + 2] + k) | 0; }
  }
  return { inked, hash, t: window.liveStats.lastT, total: data.length / 4 };
});
const first = await canvasPixels();
await waitFor(t => window.liveStats.lastT > t + 0.5, first.t);
const second = await canvasPixels();
console.log(`live_view_test: t ${first.t} -> ${second.t}: ${first.inked} / ${second.inked} of ${first.total} pixels drawn`);
if (first.inked < 500) fail(`only ${first.inked} pixels drawn: no arms`);
if (first.hash === second.hash) fail("the canvas did not change while the run advanced");

// The arms' tips as drawn must be where the state frame's q puts them (forward kinematics on the
// page against the agents' own X).
const tipError = await page.evaluate(() => {
  let worst = 0;
  scene.agents.forEach((a, i) => {
    if (!latest.q[i]) return;
    const pts = jointPoints(a, latest.q[i]), tip = pts[pts.length - 1];
    worst = Math.max(worst, Math.hypot(...tip.map((c, k) => c - latest.x[i][k])));
  });
  return worst;
});
console.log(`live_view_test: largest |FK(q) - X| over the agents: ${tipError} m`);
if (!(tipError < 1e-3)) fail(`the page's forward kinematics misses the agents' X by ${tipError} m`);

if (args.screenshot) await page.screenshot({ path: args.screenshot });

if (args.measure) {
  // Frames received and canvas redraws over a window of the run.
  const seconds = Number(args.measure);
  const before = await page.evaluate(() => ({ frames: liveStats.frames, draws: liveStats.draws, drawMs: liveStats.drawMs, bytes: liveStats.bytes, t: liveStats.lastT, at: performance.now() }));
  await page.waitForTimeout(seconds * 1000);
  const after = await page.evaluate(() => ({ frames: liveStats.frames, draws: liveStats.draws, drawMs: liveStats.drawMs, bytes: liveStats.bytes, t: liveStats.lastT, at: performance.now() }));
  const wall = (after.at - before.at) / 1000, frames = after.frames - before.frames, draws = after.draws - before.draws;
  console.log(`live_view_test: measure: ${(frames / wall).toFixed(1)} frames/s, ${(draws / wall).toFixed(1)} draws/s ` +
    `(${((after.drawMs - before.drawMs) / Math.max(draws, 1)).toFixed(2)} ms each), ` +
    `${Math.round((after.bytes - before.bytes) / Math.max(frames, 1))} bytes/frame, scenario time ${(after.t - before.t).toFixed(2)} s in ${wall.toFixed(2)} s wall`);
}

// The operator: press on the leader's ring, drag it to the target, hold it, let go.
let dragTarget = null;
if (args.drag) {
  dragTarget = args.drag.split(",").map(Number);
  await waitFor(() => scene && scene.operator && window.liveStats.lastT > 2.0, null);
  const onScreen = p => page.evaluate(q => {
    const [u, v] = project(q ?? leaderTip()), r = canvas.getBoundingClientRect();
    return [r.left + u / devicePixelRatio, r.top + v / devicePixelRatio];
  }, p);
  const from = await onScreen(null), to = await onScreen(dragTarget);
  await page.mouse.move(from[0], from[1]);
  await page.mouse.down();
  await page.mouse.move(to[0], to[1], { steps: 25 });
  // The page sends at most one command per 16 ms: two more moves, apart, so the last one sent is
  // the drag's end.
  for (const dx of [1, 0]) {
    await page.waitForTimeout(60);
    await page.mouse.move(to[0] + dx, to[1]);
  }
  // Where the page put the ring: the grab point (the leader's tip when the button went down,
  // which moved since `from` was read) plus the mouse's travel.
  const dragged = await page.evaluate(() => operator.target.slice());
  await page.waitForTimeout(3000);
  if (args.screenshot) await page.screenshot({ path: args.screenshot.replace(/\.png$/, "") + "-held.png" });
  await page.waitForTimeout(1000);
  await page.mouse.up();
  console.log(`live_view_test: dragged the leader's ring from screen (${from.map(Math.round)}) to (${to.map(Math.round)}): ` +
    `target (${dragged.map(c => c.toFixed(3))}) for (${dragTarget})`);
  if (!(Math.hypot(...dragged.map((c, k) => c - dragTarget[k])) < 0.15)) fail(`the page's ring went to (${dragged}), not near (${dragTarget})`);
  dragTarget = dragged;
}

// The run's end: its final state, or the socket closed (summary.json then says how it ended).
await waitFor(() => window.liveStats.closed || ["ok", "failed", "incomplete"].includes(window.liveStats.run), null);
const code = await runExit;
const summary = JSON.parse(readFileSync(`${args.out}/summary.json`, "utf8"));
console.log(`live_view_test: run exit ${code}, status ${summary.status}`);
if (code !== 0 || summary.status !== "ok") fail(`the run failed: exit ${code}, status ${summary.status}`);

if (dragTarget) {
  // operator.csv: what the leader received; its last held command is the drag's end.
  const rows = readFileSync(`${args.out}/operator.csv`, "utf8").trim().split("\n");
  const head = rows.shift().split(",");
  const col = name => head.indexOf(name);
  const received = rows.map(r => r.split(",").map(Number));
  const held = received.filter(r => r[col("active")] === 1);
  const releasedAt = received.find(r => r[col("active")] === 0 && held.length && r[col("step")] > held[held.length - 1][col("step")]);
  if (held.length < 5 || !releasedAt) {
    fail(`the leader received ${held.length} held commands and ${releasedAt ? "a" : "no"} release`);
  } else {
    const last = held[held.length - 1];
    const applied = dragTarget.map((_, k) => last[col(`applied${k}`)]);
    const miss = Math.hypot(...applied.map((c, k) => c - dragTarget[k]));
    console.log(`live_view_test: ${held.length} held commands, the last applied at (${applied.map(c => c.toFixed(3))}), ${miss.toFixed(4)} m from the drag's end`);
    if (!(miss < 1e-6)) fail(`the leader's last held target is ${miss} m from where the ring was dragged`);
    // timeseries.csv: the leader's X over the last second before the release.
    const series = readFileSync(`${args.out}/timeseries.csv`, "utf8").trim().split("\n");
    const names = series.shift().split(",");
    const at = name => names.indexOf(name);
    const { agent: leader, mode } = operatorOfRun();
    const release = releasedAt[col("t")];
    const lastSecond = series.map(r => r.split(",").map(Number)).filter(r => r[at("t")] > release - 1.0 && r[at("t")] <= release);
    const meanOf = values => values.reduce((a, b) => a + b, 0) / Math.max(values.length, 1);
    const distance = (r, point) => Math.hypot(...applied.map((_, k) => r[at(`x${k}`)] - point[k]));
    const leaderRows = lastSecond.filter(r => r[at("agent")] === leader);
    if (mode === "force") {
      // Force mode: Xd stays nominal and the spring pulls X toward the pointer p, against the
      // controller and the neighbours. The leader's displacement from its Xd along the direction
      // to p over the second before the release: seen 0.069 m with p = (0.95, 1.25), against
      // -0.008 to 0.009 m in the seconds without a pull of the same run (docs/operator.md).
      const pull = leaderRows.map(r => {
        const off = applied.map((_, k) => r[at(`x${k}`)] - r[at(`xd${k}`)]);
        const toward = applied.map((c, k) => c - r[at(`xd${k}`)]);
        const length = Math.hypot(...toward);
        return off.reduce((sum, o, k) => sum + o * toward[k] / length, 0);
      });
      console.log(`live_view_test: force mode: leader ${leader} pulled ${meanOf(pull).toFixed(4)} m from its Xd toward the pointer (mean over ${pull.length} rows) in the second before the release`);
      if (pull.length < 10 || !(meanOf(pull) > 0.03)) fail(`the pointer's spring did not pull the leader: ${meanOf(pull)} m toward it`);
    } else {
      const near = leaderRows.map(r => distance(r, applied));
      const mean = meanOf(near);
      console.log(`live_view_test: leader ${leader} within ${mean.toFixed(4)} m (mean over ${near.length} rows) of the target in the second before the release`);
      if (near.length < 10 || !(mean < 0.05)) fail(`the leader did not follow the drag: mean distance ${mean} m over ${near.length} rows`);
      // The followers, who know the operator only through the graph (operator.followers.share):
      // each arm with the leader's over that second. 10 cm: in sim an arm's own tracking error
      // there is up to ~4.6 cm (agent 4), and without the shared reference they stay ~0.5 m away
      // (docs/operator.md).
      const leaderAt = new Map(leaderRows.map(r => [r[at("t")], applied.map((_, k) => r[at(`x${k}`)])]));
      const followers = new Map();
      for (const r of lastSecond.filter(r => r[at("agent")] !== leader && leaderAt.has(r[at("t")]))) {
        followers.set(r[at("agent")], [...(followers.get(r[at("agent")]) ?? []), distance(r, leaderAt.get(r[at("t")]))]);
      }
      if (followers.size === 0) fail("no follower rows in the second before the release");
      for (const [id, d] of followers) {
        console.log(`live_view_test: follower ${id} within ${meanOf(d).toFixed(4)} m (mean over ${d.length} rows) of the leader in that second`);
        if (d.length < 10 || !(meanOf(d) < 0.1)) fail(`follower ${id} did not synchronize to the drag: mean distance ${meanOf(d)} m`);
      }
    }
  }
}

// The replay page `tasksync report` writes (its replay step alone: the figures are not this
// test's), opened from the file system: it draws the recorded arms and plays.
const report = fileURLToPath(new URL("../../agent/report", import.meta.url));
// Debian's interpreter, where python3-matplotlib installs, as `tasksync report` picks it.
execFileSync(process.env.TASKSYNC_PYTHON || "/usr/bin/python3", ["-c", "import sys; sys.path.insert(0, sys.argv[1]); import tasksync_report as r; " +
  "sys.exit(0 if r.write_replay(r.Run(sys.argv[2])) else 1)", report, args.out], { stdio: "inherit" });
await page.goto(pathToFileURL(`${args.out}/replay.html`).href);
await waitFor(() => window.liveStats.draws > 0 && window.liveStats.lastT > 0.2, null, 60000);
const replayFirst = await canvasPixels();
await waitFor(t => window.liveStats.lastT > t + 0.5, replayFirst.t, 60000);
const replaySecond = await canvasPixels();
console.log(`live_view_test: replay t ${replayFirst.t} -> ${replaySecond.t}: ${replayFirst.inked} pixels drawn`);
if (replayFirst.inked < 500) fail(`the replay drew only ${replayFirst.inked} pixels`);
if (replayFirst.hash === replaySecond.hash) fail("the replay's canvas did not change while it played");
await browser.close();
if (!process.exitCode) console.log("live_view_test: PASS");
