// The engine's codec of the scene buffer's optional sections, generated from their declaration
// (SCENE_SECTIONS, core/solver/scene-codec.js, whose header says what a field holds): per section
// decodeNAME(Reader&, SceneInput&) and encodeNAME(const SceneInput&, out) with the fields in the
// declared order, and decodeSceneSection / encodeSceneSections over all of them. The checks a field
// names (checkVertex, ...) and the byte helpers are api/scene_sections.cpp's, which includes this.
// scripts/gen-engine-headers.mjs writes it as scene_sections.inc; tests/cross/scene-codec.test.js
// checks that a changed declaration changes this text and the JS writer's bytes alike.
// SPDX-License-Identifier: GPL-3.0-or-later

const CPP = { i32: 'int32_t', f64: 'double' };
const cap = (n) => n[0].toUpperCase() + n.slice(1);
const isArray = (fields, f) => !!(f.record || f.fixed || fields.some((g) => g.lengthOf === f.name));
const member = (f) => f.cpp ?? f.name;

// the C++ expression of the number of items of array field f (its lengthOf sibling's local)
function countOf(fields, f, d) {
  if (f.fixed) return String(f.fixed);
  const n = fields.find((g) => g.lengthOf === f.name);
  if (!n) throw new Error(`scene section field ${f.name}: an array needs a lengthOf field or fixed`);
  return `n${d}_${n.name}`;
}

function decodeFields(sec, fields, T, d, ind) {
  const L = [];
  const where = (f) => `"${sec.tag}", "${f.name}"`;
  const read = (f) => {
    let v = `r.get<${CPP[f.type]}>()`;
    if (f.min !== undefined) v = `inRange(${v}, ${f.min}, ${f.max}, ${where(f)})`;
    if (f.check) v = `check${cap(f.check)}(s, ${v}, ${where(f)})`;
    return f.cppType === 'bool' ? `${v} != 0` : v;
  };
  for (const f of fields) {
    const m = `${T}.${member(f)}`;
    if (f.lengthOf) {
      L.push(`${ind}const int32_t n${d}_${f.name} = ${read(f)};`);
      if (f.equals) L.push(`${ind}sameCount(n${d}_${f.name}, s.${f.equals}.size(), ${where(f)});`);
    } else if (f.record) {
      const i = `i${d}`,
        e = `e${d}`;
      L.push(`${ind}for (int32_t ${i} = 0; ${i} < ${countOf(fields, f, d)}; ${i}++) {`);
      L.push(`${ind}  ${f.cppType} ${e};`, ...decodeFields(sec, f.record, e, d + 1, `${ind}  `));
      L.push(`${ind}  ${m}.push_back(std::move(${e}));`, `${ind}}`);
    } else if (f.fixed) {
      L.push(`${ind}for (${CPP[f.type]}& x : ${m}) x = ${read(f)};`);
    } else if (isArray(fields, f)) {
      const i = `i${d}`;
      const loop = `${ind}for (int32_t ${i} = 0; ${i} < ${countOf(fields, f, d)}; ${i}++)`;
      if (f.group) {
        L.push(`${loop} {`, `${ind}  std::array<${CPP[f.type]}, ${f.group}> g{};`);
        L.push(`${ind}  for (${CPP[f.type]}& x : g) x = ${read(f)};`, `${ind}  ${m}.push_back(g);`, `${ind}}`);
      } else if (f.over) L.push(`${loop} s.${f.over}[size_t(${i})].${member(f)} = ${read(f)};`);
      else L.push(`${loop} ${m}.push_back(${read(f)});`);
    } else {
      L.push(`${ind}${m} = ${read(f)};`);
    }
  }
  return L;
}

function encodeFields(sec, fields, T, d, ind) {
  const L = [];
  const put = (f, v) => `${ind}put<${CPP[f.type]}>(out, ${f.type === 'i32' ? `int32_t(${v})` : v});`;
  for (const f of fields) {
    const m = `${T}.${member(f)}`;
    if (f.lengthOf) {
      const list = fields.find((g) => g.name === f.lengthOf);
      L.push(put(f, `${list.over ? `s.${list.over}` : `${T}.${member(list)}`}.size()`));
    } else if (f.record) {
      L.push(
        `${ind}for (const ${f.cppType}& e${d} : ${m}) {`,
        ...encodeFields(sec, f.record, `e${d}`, d + 1, `${ind}  `),
      );
      L.push(`${ind}}`);
    } else if (f.group) {
      L.push(`${ind}for (const auto& g : ${m})`, `${ind}  for (${CPP[f.type]} x : g) put<${CPP[f.type]}>(out, x);`);
    } else if (f.over) {
      const v = f.cppGet ? `${f.cppGet}(e)` : `e.${member(f)}`;
      L.push(`${ind}for (const auto& e : s.${f.over}) put<${CPP[f.type]}>(out, ${v});`);
    } else if (isArray(fields, f)) {
      L.push(`${ind}for (auto x : ${m}) put<${CPP[f.type]}>(out, ${f.type === 'i32' ? 'int32_t(x)' : 'x'});`);
    } else {
      L.push(put(f, f.cppType === 'bool' ? `${m} ? 1 : 0` : m));
    }
  }
  return L;
}

/** SCENE_SECTIONS -> the text of scene_sections.inc (head: the generated-file comment). */
export function sceneSectionsInclude(sections, head = '') {
  const L = [head, '// Included by api/scene_sections.cpp inside namespace duet, after its checks and helpers.', ''];
  L.push('namespace {', '');
  for (const sec of sections) {
    L.push(`// section ${sec.tag}: ${sec.doc}`);
    L.push(
      `void decode${sec.cpp}(Reader& r, SceneInput& s) {`,
      ...decodeFields(sec, sec.fields, 's', 0, '  '),
      '}',
      '',
    );
    L.push(`void encode${sec.cpp}(const SceneInput& s, std::vector<uint8_t>& out) {`);
    L.push(`  const size_t at = beginSection(out, "${sec.tag}");`, ...encodeFields(sec, sec.fields, 's', 0, '  '));
    L.push('  endSection(out, at);', '}', '');
  }
  L.push('}  // namespace', '');
  L.push('bool decodeSceneSection(const std::string& tag, Reader& r, SceneInput& s) {');
  for (const sec of sections) L.push(`  if (tag == "${sec.tag}") return decode${sec.cpp}(r, s), true;`);
  L.push('  return false;', '}', '');
  L.push('void encodeSceneSections(const SceneInput& s, std::vector<uint8_t>& out) {');
  for (const sec of sections) L.push(`  if (${sec.cppPresent}) encode${sec.cpp}(s, out);`);
  L.push('}', '');
  return L.join('\n');
}
