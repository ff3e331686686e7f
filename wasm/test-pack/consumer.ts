// A TypeScript user of the installed package: scripts/npm-pack-test.sh compiles it with tsc --strict
// (NodeNext and Bundler resolution, no skipLibCheck) against the tarball's .d.ts files, and runs it.
// The @ts-expect-error lines fail the compile if the types degrade to `any`.
import { PnpError, loadPnpkit, type Mat3, type Pnpkit, type PoseSolution, type Problem, type Result, type Vec3 } from "pnpkit";

const pnpkit = await loadPnpkit();
const problem: Problem = {
  object_points: [[1, 0, 0], [-0.5, 0.8660254037844386, 0], [-0.5, -0.8660254037844386, 0]],
  image_points: [[0.5, 0], [-0.25, -0.4330127018922193], [-0.25, 0.4330127018922193]],
};
const result: Result = pnpkit.solve(problem);
for (const pose of result.rotation?.solutions ?? []) console.log(pose.case, pose.center);  // ... "ii" [0, 0, 2]

const truth: PoseSolution | undefined = result.rotation?.solutions.find((pose) => pose.case === "ii" && pose.R[2][2] < -0.999);
const R: Mat3 | undefined = truth?.R;
const center: Vec3 | undefined = truth?.center;
if (R === undefined || center === undefined || Math.abs(center[2] - 2) > 1e-9) throw new Error("no true pose");

try {
  pnpkit.solve({ object_points: [[0, 0, 0]], bearings: [[0, 0, 1]] });
  throw new Error("n = 1 was solved");
} catch (e) {
  if (!(e instanceof PnpError)) throw e;
  const code: string = e.code, status: number = e.status;
  console.log(code, status, e.message);  // invalid_count 2 ...
}

// @ts-expect-error: a Vec3 has three coordinates
const short: Vec3 = [1, 2];
// @ts-expect-error: a misspelt field is refused at compile time too
const typo: Problem = { object_points: [], tolerence: 1e-9 };
// @ts-expect-error: solve takes a Problem, not its JSON text
const text: Parameters<Pnpkit["solve"]>[0] = "{}";
void short, typo, text;
