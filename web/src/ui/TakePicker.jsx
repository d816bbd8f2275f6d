// The animation stacks (takes) of the opened FBX files that hold several: one select per file,
// labelled "<file> take"; choosing another reads the file again with it.
export function TakePicker({ takeInfo, onChoose }) {
  return (
    <div className="take-picker">
      {takeInfo.map(({ file, takes, take }) => (
        <label key={file} className="field">
          <span>{file} take</span>
          <select aria-label={`${file} take`} value={take} onChange={(e) => onChoose(file, e.target.value)}>
            {takes.map((t) => (
              <option key={t} value={t}>
                {t}
              </option>
            ))}
          </select>
        </label>
      ))}
    </div>
  );
}
