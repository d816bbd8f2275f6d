// The scene's characters with their colours.
export function CharacterList({ characters }) {
  if (!characters.length) return <p className="dim">No characters loaded.</p>;
  return (
    <ul className="character-list">
      {characters.map((c, i) => (
        <li key={`${i}-${c.name}`}>
          <i className="swatch" style={{ background: c.color }} aria-hidden="true" />
          <span className="character-name">{c.name}</span>
          <span className="dim">{c.parents.length} joints</span>
        </li>
      ))}
    </ul>
  );
}
