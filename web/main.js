// The page's entry: /api/info says whether this is a live run or a replay (the 3D view,
// viewer.js) or a results folder (the plots, results.js).
const info = await (await fetch('/api/info')).json();
if (info.mode === 'results') {
  const { showResults } = await import('/results.js');
  await showResults(info);
} else {
  const { showViewer } = await import('/viewer.js');
  await showViewer(info);
}
