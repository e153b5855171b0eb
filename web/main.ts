const app = document.getElementById('app');
if (app) app.querySelector('p')!.textContent = 'Arm3R: the page is being built.';
