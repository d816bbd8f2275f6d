// The scene's props (issue 18): added from files (.glb/.gltf/.bvh, core/formats/prop-file.js),
// marked moving or fixed, scaled with a character or not, removed; a shared scene brings its own
// (core/share/share-props.js). Per project: a new project starts with its share's props or none.
// Returns { props, add(file), update(index, patch), remove(index) }.
import { useCallback, useMemo, useState } from 'react';
import { useKeyed } from './useKeyed.js';
import { readPropFile } from '../../../core/formats/prop-file.js';
import { propsFromShare } from '../../../core/share/share-props.js';

export function useProps({ project, setMessage }) {
  const opened = useKeyed(project, project.id); // the project as it was opened: its share's props
  const initial = useMemo(() => {
    try {
      return propsFromShare(opened.share?.props, opened.characters?.length ?? 0);
    } catch (e) {
      setMessage({ tone: 'bad', text: `${e.message}; opened without props.` });
      return [];
    }
  }, [opened, setMessage]);
  const [own, setOwn] = useState({ id: null, list: [] });
  const props = own.id === project.id ? own.list : initial;
  const change = useCallback(
    (fn) => setOwn((o) => ({ id: project.id, list: fn(o.id === project.id ? o.list : initial) })),
    [project.id, initial],
  );

  const add = useCallback(
    async (file) => {
      const chars = project.characters ?? [];
      if (!chars.length) return;
      try {
        const bytes = new Uint8Array(await file.arrayBuffer());
        const prop = readPropFile(bytes, file.name, { fps: 1 / chars[0].frameTime, unitMeters: chars[0].unitMeters });
        change((list) => {
          const names = new Set(list.map((p) => p.name));
          let name = prop.name,
            k = 2;
          while (names.has(name)) name = `${prop.name}-${k++}`;
          return [...list, { ...prop, name }];
        });
        setMessage({
          tone: 'ok',
          text: `Added prop ${prop.name} (${prop.kind}, ${prop.frameCount} frame${prop.frameCount > 1 ? 's' : ''})`,
        });
      } catch (e) {
        setMessage({ tone: 'bad', text: `Could not add the prop: ${e?.message ?? e}` });
      }
    },
    [project.characters, change, setMessage],
  );
  const update = useCallback(
    (index, patch) =>
      change((list) =>
        list.map((p, i) => {
          if (i !== index) return p;
          const next = { ...p, ...patch };
          if (next.kind === 'fixed') next.scaleWith = null; // the environment does not grow
          return next;
        }),
      ),
    [change],
  );
  const remove = useCallback((index) => change((list) => list.filter((_, i) => i !== index)), [change]);
  return { props, add, update, remove };
}
