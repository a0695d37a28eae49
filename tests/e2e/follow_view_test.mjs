#!/usr/bin/env node
// Student mode in headless Chromium against a real partusd: an instructor page shares its camera
// (set_view), a student page (viewer token) follows it while "follow instructor camera" is on,
// keeps its own camera when it is off, joins late on the instructor's camera, and stops following
// when the student drags the view.
import { Daemon, launch, openViewer, status, waitFor, screenshot, runCases, check } from './harness.mjs';

const daemon = new Daemon('neck-bench.json');
let browser;

const near = (a, b, tol = 1e-9) => a.length === b.length && a.every((x, i) => Math.abs(x - b[i]) <= tol);
const sameCamera = (a, b) => near(a.position_m, b.position_m) && near(a.target_m, b.target_m) && near(a.up, b.up);
const show = (c) => JSON.stringify(c.position_m.map((x) => Number(x.toFixed(4))));

// The instructor's camera after a preset button, once the page has framed its bodies.
async function preset(page, name) {
  await page.click(`[data-preset="${name}"]`);
  return (await status(page)).camera;
}

async function students_follow_or_keep_their_own_camera() {
  const teacher = await openViewer(browser, daemon, 'instructor');
  const student = await openViewer(browser, daemon, 'viewer');
  check(await teacher.locator('#follow-view').isHidden(), 'the instructor page offers to follow itself');
  check(await student.locator('#follow-view').isVisible(), 'no "follow instructor camera" toggle for a viewer');
  check(await student.locator('#follow-view input').isChecked(), 'following is off by default for a viewer');

  const side = await preset(teacher, 'side');
  const dir = side.position_m.map((x, i) => x - side.target_m[i]);
  check(dir[0] > 0 && Math.abs(dir[1]) < 1e-9 && Math.abs(dir[2]) < 1e-9, `side preset looks along ${dir}`);
  const followed = await waitFor(student, (s) => sameCamera(s.camera, side),
                                 `student camera never reached the instructor's side view ${show(side)}`);
  check(Math.abs(followed.camera.fov_deg - side.fov_deg) < 1e-9, `fov ${followed.camera.fov_deg} vs ${side.fov_deg}`);
  await screenshot(student, 'student-following');

  await student.click('#follow-view input');
  const own = await waitFor(student, (s) => !s.followInstructor, 'unticking did not stop following');
  const top = await preset(teacher, 'top');
  check(!near(top.position_m, side.position_m, 1e-3), 'top and side presets give the same camera');
  const after = await waitFor(student, (s) => s.viewsReceived > own.viewsReceived && near(s.instructorView.position_m, top.position_m),
                              'the student page never received the top view');
  check(sameCamera(after.camera, own.camera), `camera moved to ${show(after.camera)} with following off`);

  // ticking it again goes to the instructor's latest view
  await student.click('#follow-view input');
  await waitFor(student, (s) => s.followInstructor && sameCamera(s.camera, top), 'ticking again did not go to the top view');
  await student.close();
  await teacher.close();
}

async function late_student_starts_on_the_instructor_camera() {
  const teacher = await openViewer(browser, daemon, 'instructor');
  const side = await preset(teacher, 'side');
  const late = await openViewer(browser, daemon, 'viewer');
  await waitFor(late, (s) => sameCamera(s.camera, side), `late student never reached the side view ${show(side)}`);
  // frames keep coming and do not move the camera back to the page's own framing
  const n = (await status(late)).frames;
  const later = await waitFor(late, (s) => s.frames > n + 10, 'no frames after joining');
  check(sameCamera(later.camera, side), `late student's camera drifted to ${show(later.camera)}`);
  await late.close();
  await teacher.close();
}

async function dragging_the_view_stops_following() {
  const teacher = await openViewer(browser, daemon, 'instructor');
  const front = await preset(teacher, 'front');
  const student = await openViewer(browser, daemon, 'viewer');
  await waitFor(student, (s) => s.followInstructor && sameCamera(s.camera, front), 'student never reached the front view');
  const box = await student.locator('#view').boundingBox();
  const x = box.x + box.width / 2, y = box.y + box.height / 2;
  await student.mouse.move(x, y);
  await student.mouse.down();
  await student.mouse.move(x + 150, y + 40, { steps: 10 });
  await student.mouse.up();
  const s = await waitFor(student, (st) => !st.followInstructor, 'dragging did not stop following');
  check(!(await student.locator('#follow-view input').isChecked()), 'toggle still ticked after a drag');
  check(!near(s.camera.position_m, front.position_m, 1e-4), 'the drag did not turn the camera');
  await preset(teacher, 'side');
  await waitFor(student, (st) => st.viewsReceived > s.viewsReceived, 'the student page never received the side view');
  check(sameCamera((await status(student)).camera, s.camera), 'the camera followed after the drag');
  await student.close();
  await teacher.close();
}

let failed = 1;
try {
  await daemon.start();
  browser = await launch();
  failed = await runCases('e2e_follow_view', [students_follow_or_keep_their_own_camera,
    late_student_starts_on_the_instructor_camera, dragging_the_view_stops_following]);
} catch (e) {
  console.log(`FAIL e2e_follow_view/setup: ${e.message}`);
} finally {
  if (browser) await browser.close();
  await daemon.stop();
}
process.exit(failed ? 1 : 0);
