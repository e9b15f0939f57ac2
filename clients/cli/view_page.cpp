/// @file The page of `uvd view`. It asks for `state` (JSON), waits for the answer, draws it,
/// and asks again `refresh_ms` later, so a slow browser asks less often and never piles up
/// requests; a stream's next frame is loaded only once its last one has. Every text from the
/// bus is set as textContent, never as HTML. After drawing, the page leaves what it rendered on
/// its elements (data-frame-index and data-box on a stream's frame, data-subgoal-index on its
/// subgoal, data-points on its curve, data-thumbs on its subgoal list, data-loaded: how many
/// frames it has shown) for headless checks.

#include "clients/cli/view_page.h"

namespace uvd::cli {

const char* const kViewPage = R"page(<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<title>uvd view</title>
<style>
body { font: 13px/1.4 sans-serif; margin: 12px; background: #f4f4f4; color: #222; }
h1 { font-size: 18px; margin: 0 0 8px; }
h1 span { font-weight: normal; font-size: 13px; color: #666; }
h1 span.down { color: #b00; }
table { border-collapse: collapse; background: #fff; }
td, th { padding: 2px 8px; border-bottom: 1px solid #ddd; text-align: left; }
tr.silent td { color: #b00; }
.stream { background: #fff; margin: 10px 0; padding: 8px; border: 1px solid #ccc; }
.stream h2 { font-size: 15px; margin: 0 0 6px; }
.meta { font-weight: normal; color: #555; font-size: 12px; }
.row { display: flex; gap: 10px; }
figure { margin: 0; }
figcaption { font-size: 12px; color: #555; }
.row figure:nth-child(-n+2) figcaption { max-width: 320px; }
img.frame, img.subgoal { width: 320px; height: 240px; object-fit: contain; background: #ddd;
  display: block; }
canvas.curve { width: 480px; height: 240px; background: #fff; border: 1px solid #ddd;
  display: block; }
.strip { display: flex; gap: 4px; margin-top: 6px; flex-wrap: wrap; }
.strip figure { border: 2px solid transparent; }
.strip figure.current { border-color: #2ca02c; }
.strip img { width: 96px; height: 72px; object-fit: contain; background: #ddd; display: block; }
.legend i { display: inline-block; width: 18px; height: 3px; vertical-align: middle;
  margin: 0 4px; }
#errors li { font-family: monospace; font-size: 12px; }
.empty { color: #777; }
</style>
</head>
<body data-polls="0">
<h1>uvd view <span id="conn">connecting...</span></h1>
<table id="daemons">
<thead><tr><th>uvdd</th><th>serves</th><th>up</th><th>encoder</th><th>workers</th><th>tasks</th>
<th>errors</th><th>streams</th><th>heard</th></tr></thead>
<tbody></tbody>
</table>
<div id="streams"></div>
<h2 style="font-size:15px">Errors <span id="error-count" class="meta"></span></h2>
<ol id="errors"></ol>
<script>
"use strict";
const $ = (id) => document.getElementById(id);
const cards = new Map();  // stream id -> its card
let period = 250;
let polls = 0;

function el(tag, cls, text) {
  const e = document.createElement(tag);
  if (cls) e.className = cls;
  if (text !== undefined) e.textContent = text;
  return e;
}
function fmt(x, digits) {
  return (typeof x === "number" && Number.isFinite(x)) ? x.toFixed(digits) : "-";
}
function box(e) {
  const r = e.getBoundingClientRect();
  return [r.left + window.scrollX, r.top + window.scrollY, r.width, r.height]
      .map(Math.round).join(",");
}
function thumbUrl(task, index, version) {
  return "thumb?task=" + encodeURIComponent(task) + "&i=" + index + "&v=" +
         encodeURIComponent(version);
}

function makeCard(id) {
  const root = el("div", "stream");
  root.dataset.stream = id;
  const title = el("h2", null, id);
  const meta = el("span", "meta");
  title.append(" ", meta);
  const row = el("div", "row");
  const f1 = el("figure"), frame = el("img", "frame"), cap1 = el("figcaption", null, "no frame yet");
  f1.append(frame, cap1);
  const f2 = el("figure"), sub = el("img", "subgoal"), cap2 = el("figcaption", null, "no subgoal");
  f2.append(sub, cap2);
  const f3 = el("figure"), canvas = el("canvas", "curve"), cap3 = el("figcaption", "legend");
  canvas.width = 480;
  canvas.height = 240;
  const swatch = (color) => { const i = el("i"); i.style.background = color; return i; };
  cap3.append(swatch("#1f77b4"), "normalized distance", swatch("#ff7f0e"), "reward", " by frame");
  f3.append(canvas, cap3);
  row.append(f1, f2, f3);
  const strip = el("div", "strip");
  strip.dataset.thumbs = "0";
  root.append(title, row, strip);
  const card = { root, meta, frame, cap1, sub, cap2, canvas, strip, frameSeq: -1,
                 frameLoading: false, loadingSince: 0, subKey: "", subLoading: false,
                 stripKey: "" };
  frame.onload = () => {
    card.frameLoading = false;
    frame.dataset.frameIndex = card.pendingIndex;
    frame.dataset.frameSeq = card.pendingSeq;
    frame.dataset.loaded = String(+(frame.dataset.loaded || 0) + 1);
  };
  frame.onerror = () => { card.frameLoading = false; };
  sub.onload = () => {
    card.subLoading = false;
    sub.dataset.subgoalIndex = card.pendingSub;
    sub.dataset.subgoalTask = card.pendingTask;
  };
  sub.onerror = () => { card.subLoading = false; };
  return card;
}

function drawCurve(canvas, c) {
  const ctx = canvas.getContext("2d");
  const W = canvas.width, H = canvas.height, L = 44, R = 44, T = 10, B = 20;
  ctx.fillStyle = "#fff";
  ctx.fillRect(0, 0, W, H);
  ctx.strokeStyle = "#bbb";
  ctx.lineWidth = 1;
  ctx.strokeRect(L, T, W - L - R, H - T - B);
  ctx.font = "11px sans-serif";
  const n = c.frame_index.length;
  canvas.dataset.points = n;
  if (!n) {
    ctx.fillStyle = "#777";
    ctx.fillText("no goals yet", L + 10, T + 20);
    return;
  }
  const finite = (a) => a.filter((v) => typeof v === "number" && Number.isFinite(v));
  const x0 = Math.min(...c.frame_index), x1 = Math.max(x0 + 1, ...c.frame_index);
  const dn = finite(c.normalized_distance), rw = finite(c.reward);
  const dmax = Math.max(1, ...dn);
  const rmin = Math.min(0, ...rw);
  const rmax = Math.max(rmin + 1e-6, ...rw);
  const X = (f) => L + (f - x0) / (x1 - x0) * (W - L - R);
  const Y = (v, lo, hi) => T + (1 - (v - lo) / (hi - lo)) * (H - T - B);
  const series = (values, lo, hi, color) => {
    ctx.strokeStyle = color;
    ctx.fillStyle = color;
    ctx.lineWidth = 2;
    ctx.beginPath();
    let started = false;
    for (let i = 0; i < n; ++i) {
      const v = values[i];
      if (typeof v !== "number" || !Number.isFinite(v)) continue;
      const x = X(c.frame_index[i]), y = Y(v, lo, hi);
      if (started) ctx.lineTo(x, y); else ctx.moveTo(x, y);
      started = true;
    }
    ctx.stroke();
    for (let i = 0; i < n; ++i) {
      const v = values[i];
      if (typeof v !== "number" || !Number.isFinite(v)) continue;
      ctx.beginPath();
      ctx.arc(X(c.frame_index[i]), Y(v, lo, hi), 2.5, 0, 2 * Math.PI);
      ctx.fill();
    }
  };
  series(c.normalized_distance, 0, dmax, "#1f77b4");
  series(c.reward, rmin, rmax, "#ff7f0e");
  ctx.fillStyle = "#1f77b4";
  ctx.textAlign = "right";
  ctx.fillText(fmt(dmax, 2), L - 4, T + 10);
  ctx.fillText("0", L - 4, H - B);
  ctx.fillStyle = "#ff7f0e";
  ctx.textAlign = "left";
  ctx.fillText(fmt(rmax, 2), W - R + 4, T + 10);
  ctx.fillText(fmt(rmin, 2), W - R + 4, H - B);
  ctx.fillStyle = "#555";
  ctx.fillText(String(x0), L, H - 6);
  ctx.textAlign = "right";
  ctx.fillText(String(x1), W - R, H - 6);
  canvas.dataset.lastFrame = c.frame_index[n - 1];
}

function renderStream(card, st, tasks) {
  const g = st.goal, ss = st.status, fr = st.frame;
  const role = ss ? ss.role : (fr ? fr.role : "-");
  const parts = [role];
  const episode = g ? g.episode : (ss ? ss.episode : (fr ? fr.episode : ""));
  if (episode) parts.push("episode " + episode);
  if (st.task_id) parts.push("task " + st.task_id);
  if (g) {
    parts.push("goal " + Math.min(g.next_goal_index, g.num_goals) + "/" + g.num_goals +
               (g.done ? " (done)" : ""),
               "dn " + fmt(g.normalized_distance, 3), "reward " + fmt(g.reward, 3));
  }
  if (ss) {
    parts.push(fmt(ss.fps, 1) + " fps", "received " + ss.received, "dropped " + ss.dropped,
               "rejected " + ss.rejected, "p50 " + fmt(ss.latency_p50_ms, 1) + " ms");
  }
  if (st.daemon) parts.push("on " + st.daemon);
  card.meta.textContent = "  " + parts.join(" \u00b7 ");

  // The latest frame, once the one before it has loaded.
  if (fr && fr.seq !== card.frameSeq &&
      (!card.frameLoading || Date.now() - card.loadingSince > 5000)) {
    card.frameSeq = fr.seq;
    card.pendingIndex = fr.frame_index;
    card.pendingSeq = fr.seq;
    card.frameLoading = true;
    card.loadingSince = Date.now();
    card.frame.src = "frame?stream=" + encodeURIComponent(st.stream) + "&seq=" + fr.seq;
    card.cap1.textContent = "frame " + fr.frame_index + " of " + fr.episode + " (" + fr.encoding +
        (fr.width > 0 ? " " + fr.width + "x" + fr.height : "") + ")";
  } else if (!fr) {
    card.cap1.textContent = "no frame (the stream sends embeddings, or nothing yet)";
  }

  // The current subgoal of the followed task (a demo: its newest subgoal so far).
  const task = st.task_id ? tasks[st.task_id] : undefined;
  const count = task ? task.subgoal_frames.length : 0;
  let current = -1;
  if (count > 0) {
    if (g && g.task_id === st.task_id) current = Math.min(Math.max(g.next_goal_index, 0), count - 1);
    else if (role === "demo") current = count - 1;
  }
  const version = task ? (task.is_final ? "final:" : "provisional:") + task.subgoal_frames.join(",") : "";
  if (current >= 0) {
    const key = st.task_id + "#" + current + "#" + version;
    if (key !== card.subKey && !card.subLoading) {
      card.subKey = key;
      card.pendingSub = current;
      card.pendingTask = st.task_id;
      card.subLoading = true;
      card.sub.src = thumbUrl(st.task_id, current, version);
    }
    card.cap2.textContent = "subgoal " + current + " of " + count + " (demo frame " +
        task.subgoal_frames[current] + ")" + (task.is_final ? "" : ", provisional");
  } else {
    card.cap2.textContent = !st.task_id ? "follows no task" :
        task ? "task " + st.task_id + " (no goal yet)" : "asking uvdd for task " + st.task_id;
  }

  // The task's subgoal list, the current one framed.
  const stripKey = task ? st.task_id + "#" + version : "";
  if (stripKey !== card.stripKey) {
    card.stripKey = stripKey;
    card.strip.replaceChildren();
    card.strip.dataset.thumbs = "0";
    for (let i = 0; i < count; ++i) {
      const f = el("figure"), img = el("img");
      img.onload = () => { card.strip.dataset.thumbs = String(+card.strip.dataset.thumbs + 1); };
      img.src = thumbUrl(st.task_id, i, version);
      f.append(img, el("figcaption", null, i + ": frame " + task.subgoal_frames[i]));
      card.strip.append(f);
    }
  }
  Array.from(card.strip.children).forEach((f, i) => f.classList.toggle("current", i === current));

  drawCurve(card.canvas, st.curve);
  card.frame.dataset.box = box(card.frame);
  card.sub.dataset.box = box(card.sub);
  card.canvas.dataset.box = box(card.canvas);
}

function renderDaemons(daemons) {
  const body = $("daemons").tBodies[0];
  body.replaceChildren();
  if (!daemons.length) {
    const tr = el("tr"), td = el("td", "empty",
        "no uvdd heard yet (is it running, with this --prefix, on this --lcm-url?)");
    td.colSpan = 9;
    tr.append(td);
    body.append(tr);
  }
  for (const d of daemons) {
    const silent = d.silent_s > 3;
    const tr = el("tr", silent ? "silent" : "");
    let serves = d.shard_count > 1 ? "shard " + d.shard_index + "/" + d.shard_count : "every stream";
    if (d.stream_patterns) serves += " matching " + d.stream_patterns;
    if (d.answers_library) serves += ", library";
    const cells = [d.id || "-", serves, fmt(d.uptime_s, 0) + " s", d.encoder + " (dim " + d.dim + ")",
                   d.workers, d.num_tasks,
                   d.errors + (d.errors_suppressed ? " (+" + d.errors_suppressed + " held back)" : ""),
                   d.num_streams + (d.streams_evicted ? " (" + d.streams_evicted + " evicted)" : ""),
                   silent ? "SILENT for " + fmt(d.silent_s, 0) + " s" : fmt(d.silent_s, 1) + " s ago"];
    for (const c of cells) tr.append(el("td", null, String(c)));
    body.append(tr);
  }
  document.body.dataset.daemons = daemons.length;
}

function renderErrors(errors, total) {
  $("error-count").textContent = total ? total + " since the viewer started, the newest first" : "none";
  const list = $("errors");
  list.replaceChildren();
  for (let i = errors.length - 1; i >= 0; --i) {
    const e = errors[i];
    const where = [e.stream, e.episode, e.frame_index >= 0 ? "frame " + e.frame_index : ""]
        .filter(Boolean).join(" ");
    const when = new Date(e.utime / 1000).toISOString().substring(11, 23);
    list.append(el("li", null, when + " " + e.code + (where ? " [" + where + "]" : "") + " on " +
                   e.channel + ": " + e.text));
  }
}

function render(s) {
  if (s.viewer.refresh_ms > 0) period = s.viewer.refresh_ms;
  renderDaemons(s.daemons);
  const container = $("streams");
  const seen = new Set();
  for (const st of s.streams) {
    seen.add(st.stream);
    let card = cards.get(st.stream);
    if (!card) {
      card = makeCard(st.stream);
      cards.set(st.stream, card);
    }
    container.append(card.root);  // in the state's order
  }
  for (const [id, card] of cards) {
    if (!seen.has(id)) {
      card.root.remove();
      cards.delete(id);
    }
  }
  let empty = $("no-streams");
  if (!s.streams.length && !empty) {
    empty = el("p", "empty", "no streams yet");
    empty.id = "no-streams";
    container.append(empty);
  } else if (s.streams.length && empty) {
    empty.remove();
  }
  for (const st of s.streams) renderStream(cards.get(st.stream), st, s.tasks);
  renderErrors(s.errors, s.viewer.errors);
  document.body.dataset.streams = s.streams.length;
}

async function poll() {
  try {
    const answer = await fetch("state", { cache: "no-store" });
    if (!answer.ok) throw new Error("HTTP " + answer.status);
    render(await answer.json());
    document.body.dataset.polls = String(++polls);
    $("conn").textContent = "live, every " + period + " ms";
    $("conn").className = "";
  } catch (e) {
    $("conn").textContent = "uvd view does not answer (" + e.message + ")";
    $("conn").className = "down";
  }
  setTimeout(poll, period);
}
poll();
</script>
</body>
</html>
)page";

}  // namespace uvd::cli
