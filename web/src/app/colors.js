// Character colours: distinct on the dark stage and for common colour-vision deficiencies
// (orange / blue first), then further hues for scenes with more characters.
export const CHARACTER_COLORS = ['#f08a3c', '#4a90e8', '#5cc48a', '#d35fb7', '#e8d44a', '#8d7be0'];

export function characterColor(index) {
  return CHARACTER_COLORS[index % CHARACTER_COLORS.length];
}
