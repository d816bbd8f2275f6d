// View switches for the performers' target characters (shown once one is loaded): the target
// characters or the capsules (one click), the naive rotation copy instead of the solved motion,
// wrists and ankles put on the solved ones (two-bone IK, the CLI's --limb-ik: the rig keeps its
// bone lengths, elbows and knees bend), the target's rest pose over the capture (beside the
// capsules), and the mapped chains in colour.
import { Toggle } from './Toggle.jsx';

export function TargetToggles({ layers, setLayer, solved }) {
  return (
    <div className="toggles target-toggles">
      <Toggle
        label="Target characters"
        checked={layers.targets}
        onChange={setLayer('targets')}
        hint={layers.targets && !solved && !layers.naive ? 'after the solve' : null}
      />
      <Toggle label="Naive copy (rotations)" checked={layers.naive} onChange={setLayer('naive')} />
      <Toggle
        label="Hands and feet on the solve (IK)"
        checked={layers.limbIK}
        onChange={setLayer('limbIK')}
        hint={layers.limbIK ? 'exports too' : null}
      />
      <Toggle
        label="Target rest pose (ghost)"
        checked={layers.restGhost}
        onChange={setLayer('restGhost')}
        hint={layers.restGhost && layers.targets && solved ? 'with the capsules' : null}
      />
      <Toggle label="Mapped chains" checked={layers.chains} onChange={setLayer('chains')} />
    </div>
  );
}
