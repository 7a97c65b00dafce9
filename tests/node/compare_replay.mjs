// Compares the perception of `stepaside replay` (its diagnostics.jsonl) with that of the
// in-process closed-loop run of the same data (`stepaside sim`'s report.html, whose embedded
// run data holds every Pipeline cycle). The same perception, cycle for cycle, means:
//   - the same cycles (by time), and a safety stop in the same cycles;
//   - the same confirmed tracks, by id, each at the same filtered position within `--tolerance`
//     metres and with the same velocity within `--velocity-tolerance` m/s (each plus the
//     report's rounding to 0.01 per axis).
// Usage: node compare_replay.mjs REPORT.html DIAGNOSTICS.jsonl [--tolerance M] [--velocity-tolerance M/S]
//        [--min-track-cycles N]
// Exit status 1 when they differ, or when fewer than N cycles see a track (nothing was compared).
import { readFile } from "node:fs/promises";

const args = process.argv.slice(2);
const [reportFile, diagnosticsFile] = args;
const option = (name, fallback) => {
  const at = args.indexOf(name);
  return at >= 0 ? Number(args[at + 1]) : fallback;
};
const tolerance = option("--tolerance", 0.001);
const velocityTolerance = option("--velocity-tolerance", 0.01);
const minTrackCycles = option("--min-track-cycles", 10);
if (!reportFile || !diagnosticsFile || !(tolerance >= 0) || !(velocityTolerance >= 0) || !(minTrackCycles >= 0)) {
  console.error(
    "usage: node compare_replay.mjs REPORT.html DIAGNOSTICS.jsonl [--tolerance M] [--velocity-tolerance M/S] [--min-track-cycles N]",
  );
  process.exit(2);
}

const html = await readFile(reportFile, "utf8");
const dataLine = html.split("\n").find((l) => l.startsWith("const DATA = "));
if (!dataLine) {
  console.error(`${reportFile}: no run data (const DATA = ...) in the report`);
  process.exit(1);
}
const report = JSON.parse(dataLine.slice("const DATA = ".length).replace(/;\s*$/, ""));
// One frame per simulated period; a frame's cycle is the Pipeline step at its time.
const inProcess = report.frames.filter((f) => f.cycle).map((f) => ({ t: f.t, stop: !!f.cycle.stop, tracks: f.cycle.tracks }));
const replay = (await readFile(diagnosticsFile, "utf8"))
  .split("\n")
  .filter((l) => l.length > 0)
  .map((l) => JSON.parse(l))
  .map((d) => ({ t: d.t, stop: d.stop_reason !== "", tracks: d.tracks }));

const failures = [];
const fail = (what) => {
  if (failures.length < 20) console.error(`FAIL ${what}`);
  failures.push(what);
};
const key = (t) => Math.round(t * 1e3);  // cycle times to the ms
const replayAt = new Map(replay.map((c) => [key(c.t), c]));
if (replay.length !== inProcess.length) fail(`${replay.length} replayed cycles, ${inProcess.length} in process`);

const rounding = 0.005 * Math.SQRT2;  // the report's, on a 2D vector
let trackCycles = 0, positions = 0, worst = 0, worstVelocity = 0;
for (const c of inProcess) {
  const r = replayAt.get(key(c.t));
  if (!r) {
    fail(`t=${c.t}: no replayed cycle`);
    continue;
  }
  if (r.stop !== c.stop) fail(`t=${c.t}: safety stop in process ${c.stop}, in the replay ${r.stop}`);
  const ids = (tracks) => tracks.map((tr) => tr.id).sort((a, b) => a - b).join(",");
  if (ids(r.tracks) !== ids(c.tracks)) {
    fail(`t=${c.t}: tracks [${ids(c.tracks)}] in process, [${ids(r.tracks)}] in the replay`);
    continue;
  }
  if (c.tracks.length > 0) ++trackCycles;
  for (const tr of c.tracks) {
    const other = r.tracks.find((x) => x.id === tr.id);
    const d = Math.hypot(other.p[0] - tr.p[0], other.p[1] - tr.p[1]);
    const dv = Math.hypot(other.v[0] - tr.v[0], other.v[1] - tr.v[1]);
    worst = Math.max(worst, d);
    worstVelocity = Math.max(worstVelocity, dv);
    ++positions;
    if (d > tolerance + rounding)
      fail(`t=${c.t}: track ${tr.id} at (${tr.p}) in process, (${other.p.map((x) => x.toFixed(4))}) in the replay`);
    if (dv > velocityTolerance + rounding)
      fail(`t=${c.t}: track ${tr.id} moving (${tr.v}) in process, (${other.v.map((x) => x.toFixed(4))}) in the replay`);
  }
}
if (trackCycles < minTrackCycles) fail(`only ${trackCycles} cycles see a track (want ${minTrackCycles}): nothing to compare`);

console.log(
  `${inProcess.length} cycles, ${trackCycles} with tracks, ${positions} track positions compared, ` +
    `largest difference ${worst.toFixed(4)} m and ${worstVelocity.toFixed(4)} m/s (the report rounds to 0.01)`,
);
console.log(failures.length === 0 ? "same perception" : `${failures.length} differences`);
process.exit(failures.length === 0 ? 0 : 1);
